<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS (2.14) profile of every participant of the project, set by scripts/env.sh
     (FASTRTPS_DEFAULT_PROFILES_FILE): user data over UDPv4 only, never over shared memory.

     Why: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (the suite's, every test's and the tools') rmw_fastrtps
     turns Fast DDS's built-in transports off and adds its own, shared memory and UDPv4, so
     FASTDDS_BUILTIN_TRANSPORTS=UDPv4 does not apply there. A node killed with SIGKILL leaves its shared-memory
     port behind, and another process writing to the same reader waits in publish: the sim's tick thread sat
     1.000 s in a futex of a shared-memory port right after the current controller was killed, and a probe
     writer 0.33-1.0 s in 3 of 24 kills of another writer, 0 of 24 with this profile (docs/notebook.md,
     "The stall in the suite's fault test"; eProsima/Fast-DDS#5469).

     How: a participant announces its default unicast locators for user data; listing a UDPv4 one (no
     address: every interface, as Fast DDS's own default) leaves it no shared-memory locator, so no writer
     pushes into a port of its. Discovery is left to rmw (LOCALHOST: unicast to 127.0.0.1; SUBNET:
     multicast). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="aic_udp_only" is_default_profile="true">
      <rtps>
        <defaultUnicastLocatorList>
          <locator><udpv4/></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
