<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profiles of the hexapod's processes (scripts/env.sh sets
     FASTRTPS_DEFAULT_PROFILES_FILE to it unless the caller chose a profile file).

     Two changes from Fast DDS 2.14's defaults.

     A participant announces itself every 0.25 s instead of every 3 s. On localhost
     (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) a newcomer's first announcements go to the ports
     of the first few participants only (Fast DDS's initial peers range), and every other
     participant learns of it at its next periodic announcement:
     a graph of a dozen processes took 1.3-3.9 s to connect, 1.3 s with this (measured on
     case 1, composed, 2 cores). The cost is one participant announcement (a few hundred bytes)
     per participant every 0.25 s. Lease duration (20 s) and the initial announcements (5 at
     0.1 s) are Fast DDS's.

     A reliable writer with unacknowledged data sends a heartbeat every 0.2 s instead of every
     3 s. A reader acknowledges on a heartbeat, so a driver that waits for its last messages
     to be acknowledged before it exits (ros_interface.wait_for_acks, at most 1 s) waited the
     whole second in most runs: a 3 s run's end took 1.4 s, 0.5 s with this. The cost, a
     heartbeat and its answer per writer with data in flight every 0.2 s, is small: a 30 s
     case 4 run, composed, took 7.0 s without it and 7.2 s with a 0.1 s period. -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <participant profile_name="hexapod_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="hexapod_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
