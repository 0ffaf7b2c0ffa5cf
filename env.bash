# Source this at the repository root: a shell in mailbot's environment (venv, devel space, ROS_HOME).
# Safe under `set -eu` callers.
_mailbot_root=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export MAILBOT_ROOT=$_mailbot_root
export PATH=/usr/bin:$PATH                           # P1: Debian python3 ahead of pyenv shims
if [ -f "$_mailbot_root/.venv/bin/activate" ]; then
  VIRTUAL_ENV_DISABLE_PROMPT=1 . "$_mailbot_root/.venv/bin/activate"
fi
export ROS_HOME=${ROS_HOME:-$_mailbot_root/.ros_home}   # logs and test results stay in the repo
# localhost unless this machine names its address (a fleet: ROS_IP or ROS_HOSTNAME, README Deployment);
# ROS_HOSTNAME wins over ROS_IP, so it is not set beside a ROS_IP
if [ -z "${ROS_IP:-}" ]; then export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}; fi
mkdir -p "$ROS_HOME"
if [ -f "$_mailbot_root/catkin_ws/devel/setup.bash" ]; then
  case $- in *u*) _mailbot_u=1; set +u ;; *) _mailbot_u= ;; esac   # P5
  . "$_mailbot_root/catkin_ws/devel/setup.bash"
  [ -n "$_mailbot_u" ] && set -u
  unset _mailbot_u
fi
# test-only code (toy world, QR scenes, a roscore of one's own) for the tests, benches and make bags
export PYTHONPATH="$_mailbot_root/test/support${PYTHONPATH:+:$PYTHONPATH}"
# roscd/rosls (P6)
[ -f /usr/share/bash-completion/completions/rosbash ] && [ -n "${PS1:-}" ] && . /usr/share/bash-completion/completions/rosbash
unset _mailbot_root
