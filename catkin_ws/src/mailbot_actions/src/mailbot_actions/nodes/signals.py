"""ROS node: the robot's lights and sounds for people (mailbot_actions.signals).

:Subscribes:
    battery/charge_ratio (std_msgs/Float32), outbox (std_msgs/String: the agent's broadcasts)
:Publishes:
    power_led (std_msgs/UInt8MultiArray [colour, intensity], latched), define_song (create_driver/DefineSong),
    play_song (create_driver/PlaySong): create_driver's inputs
"""
import rospy
from std_msgs.msg import Float32, String, UInt8MultiArray

from create_driver.msg import DefineSong, PlaySong
from mailbot_actions.signals import PowerLed, song_for
from mailbot_common.node_main import run_node


class Signals:
    def __init__(self) -> None:
        self.led = PowerLed()
        # latched: sent once per colour change, so a driver that connects (or respawns) later gets it too
        self.pub_led = rospy.Publisher("power_led", UInt8MultiArray, queue_size=5, latch=True)
        self.pub_define = rospy.Publisher("define_song", DefineSong, queue_size=5)
        self.pub_play = rospy.Publisher("play_song", PlaySong, queue_size=5)
        rospy.Subscriber("battery/charge_ratio", Float32, self.on_ratio, queue_size=5)
        rospy.Subscriber("outbox", String, self.on_outbox, queue_size=20)

    def on_ratio(self, msg: Float32) -> None:
        led = self.led.on_ratio(msg.data)
        if led is not None:
            self.pub_led.publish(UInt8MultiArray(data=list(led)))

    def on_outbox(self, msg: String) -> None:
        song = song_for(msg.data)
        if song is None:
            return
        rospy.loginfo("signals: song %d for %s", song.number, msg.data)
        # defined each time: an OI re-initialised since would have forgotten it
        self.pub_define.publish(DefineSong(song=song.number, length=len(song.notes), notes=list(song.notes),
                                           durations=list(song.durations)))
        # play a moment later: define_song and play_song are two connections, and a play that
        # overtook its definition would play the song slot's old tune
        rospy.Timer(rospy.Duration(0.2), lambda _: self.pub_play.publish(PlaySong(song=song.number)),
                    oneshot=True)


def main() -> None:
    run_node("signals", Signals)
