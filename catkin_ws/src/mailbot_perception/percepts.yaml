# The percepts the perception nodes publish on `perceptions` (for `check_asl --lint --manifest THIS`);
# test/test_percept_manifest.py checks it against battery.py, line_sensor.py, navigation.py and
# post_tracker.py.
percepts:
  battery/1:
    args: [[low, ok, full]]
    by: battery_translator
  line/1:
    args: [[center, left, right, across, lost]]
    by: sensor_node
  postPoint/2:           # postPoint(CURRENT,PREVIOUS): posts of the map, PREVIOUS unknown at first
    args: [atom, atom]
    by: sensor_node
  direction/2:           # direction(DESTINATION,DIRECTION); direction(unknown,unknown) before setDestination
    args: [atom, [forward, right, behind, left, arrived, unknown]]
    by: navigator
