<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS 2.9 loopback-only participant profile, equivalent to pronk's PRONK_LOCALHOST_ONLY=1
     (services/src/dds_environment.cpp applyLocalhostOnly): UDPv4 whitelisted to 127.0.0.1, no multicast,
     initial peers 127.0.0.1 for participant ids 0..31, plus shared memory.
     For rclpy / ros2 CLI (rmw_fastrtps_cpp) users on the same host:
       export FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/dds/localhost_only.xml
       unset ROS_LOCALHOST_ONLY   # Humble; Jazzy: ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT
     (see shared/reference/dds_ros2_interop.md section 9, whitelist pitfall). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pronk_udp_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>pronk_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="pronk_localhost_only" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>pronk_udp_lo</transport_id>
          <transport_id>pronk_shm</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
