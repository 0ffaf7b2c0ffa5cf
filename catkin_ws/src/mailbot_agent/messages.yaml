# The messages the user interface sends the agent (mailbot_agent.progress.mission_messages), for
# `check_asl --lint --manifest THIS`: each achieve needs a plan, each tell is a belief the program may read.
achieve:
  collectAndDeliverMail/2:
    args: [atom, atom]
    by: user_interface
tell:
  dockStation/1:
    args: [atom]
    by: user_interface
