#!/usr/bin/env bash
# roslaunch's <machine env-loader=...> (launch/fleet_machines.launch): the command of a node started
# from the server runs on the robot in mailbot's environment. The robot's own address comes from
# ~/.config/mailbot/ros.env if it is there (one line: export ROS_IP=192.168.50.12), so the robot's
# nodes advertise an address the server can reach (README, Deployment).
set -e
if [ -f "$HOME/.config/mailbot/ros.env" ]; then . "$HOME/.config/mailbot/ros.env"; fi
. "$(cd "$(dirname "$0")/.." && pwd)/env.bash"
exec "$@"
