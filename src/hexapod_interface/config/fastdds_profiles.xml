<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS participant profile of the hexapod's processes (scripts/env.sh sets
     FASTRTPS_DEFAULT_PROFILES_FILE to it unless the caller chose a profile file).

     One change from Fast DDS 2.14's defaults: a participant announces itself every 0.25 s
     instead of every 3 s. On localhost (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) a newcomer's
     first announcements go to the ports of the first few participants only (Fast DDS's initial
     peers range), and every other participant learns of it at its next periodic announcement:
     a graph of a dozen processes took 1.3-3.9 s to connect, 1.3 s with this (measured on
     case 1, composed, 2 cores). The cost is one participant announcement (a few hundred bytes)
     per participant every 0.25 s. Lease duration (20 s) and the initial announcements (5 at
     0.1 s) are Fast DDS's. -->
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
  </profiles>
</dds>
