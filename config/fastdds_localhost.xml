<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the turbo_rig nodes: DDS traffic stays on this machine.
  ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST alone still leaves Fast DDS binding its UDP sockets
  on 0.0.0.0 and on the external address (measured with /proc/<pid>/net/udp). Here:
  - transports: shared memory, and UDPv4 restricted to the loopback interface (an interface
    allow-list of 127.0.0.1), instead of the builtin UDPv4 on every interface;
  - discovery: unicast to the well-known ports of 127.0.0.1 (initial peers), metatraffic
    on 127.0.0.1; no multicast socket is opened (checked);
  - user traffic: the transports' default locators, i.e. shared memory between the rig's
    processes and UDP on 127.0.0.1 (the allow-list) as the fallback. No
    defaultUnicastLocatorList: listing 127.0.0.1 there forced every message onto UDP
    (a publish cost 36 us instead of 19 us over shared memory, measured). Note: an empty
    metatrafficMulticastLocatorList element makes Fast DDS 2.14 drop the whole profile
    silently, and so does a <dds> root element: keep <profiles> as the root.
  `turbo-rig rig` and scripts/test.sh set FASTDDS_DEFAULT_PROFILES_FILE (and the older
  FASTRTPS_DEFAULT_PROFILES_FILE) to this file; the network option of `turbo-rig rig` leaves the
  middleware's defaults (docs/reliability.md).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>turbo_rig_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>turbo_rig_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- initial peers: the unicast ports of participants 0..31 on 127.0.0.1 (default 4,
             which leaves participants 4 and up of a domain unable to find each other) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="turbo_rig_localhost" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>turbo_rig_shm</transport_id>
          <transport_id>turbo_rig_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
</profiles>
