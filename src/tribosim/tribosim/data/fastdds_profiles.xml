<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of a tribosim run: tribosim.launcher.nodes.dds_environment sets
  FASTRTPS_DEFAULT_PROFILES_FILE to this file for the launcher and every node it
  starts, unless the user set a profiles file of their own. ROS QoS (reliability,
  durability, depth) still come from the nodes; docs/design/ros_protocol.md 14.3.

  Writers: reliable writers announce what they sent with a heartbeat every 50 ms
  instead of Fast DDS's default 3 s. The master waits, before it states the run's
  outcome, until the recorder acknowledged every kinematics, roller-state and /clock
  message (wait_for_all_acked): with the default period the last acknowledgement came
  0.9-1.1 s after the last step, with 50 ms 0.03 s (measured, make run). A heartbeat
  is a small message per writer and period: the stepping did not change (measured).

  Participants: 20 initial announcements 50 ms apart (default 5 at 100 ms). With the
  default, a participant created while the others were busy starting could miss them
  and wait for the next periodic announcement: the launcher's status watch then saw
  the master's first step about 2 s late in half the runs (start-up reported 4.1 s
  against 1.9 s), and once not at all in a 4 s run.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="tribosim_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>20</count>
            <period><sec>0</sec><nanosec>50000000</nanosec></period>
          </initialAnnouncements>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="tribosim_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
