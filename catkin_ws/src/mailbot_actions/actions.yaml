# The actions the action translator accepts (src/mailbot_actions/translation.py): every other action
# is refused and stops the robot. `check_asl --lint --manifest THIS` reads agent programs against it;
# test/test_action_manifest.py checks it against the translator, both ways.
actions:
  drive/1:
    args: [[forward, left, right, stop, spiral]]
    by: action_translator
  turn/1:
    args: [[left, right]]
    by: action_translator
  station/1:
    args: [[dock, undock]]
    by: action_translator
  setDestination/1:      # any post of the map: the navigator refuses one the map does not have
    args: [atom]
    by: action_translator
