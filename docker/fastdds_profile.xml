<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS 2.9 profile of every process in docker/compose.yaml (FASTRTPS_DEFAULT_PROFILES_FILE). Each
     container is a host of its own for Fast DDS, with its own /dev/shm: shared memory between containers cannot
     work, so the participants use UDPv4 alone. Discovery is SIMPLE discovery by unicast to the other services
     by name (NEUROLOCO_DISCOVERY in docker/compose.yaml), or, with that variable empty, the default one over
     multicast (239.255.0.1), measured to work on the compose bridge network (docker/README.md). dds::Node loads this file
     and starts from the factory's default participant QoS, so this default profile applies; the code then sets
     the participant lease (2 s, announced every 0.5 s) itself. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udpv4</transport_id>
      <type>UDPv4</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="neuroloco_compose" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>udpv4</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
