<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS 2.9 QoS profiles of jointflow. Loaded by every service through the config's
     dds.profiles_file; dds.participant_profile picks a participant profile below.
     Why each setting is what it is: docs/ARCHITECTURE.md ("QoS"). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Tests / single host: UDP on loopback only (discovery) plus shared memory (data). -->
      <transport_descriptor>
        <transport_id>jf_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Unicast discovery sends to the ports of participant ids 0..N-1 of each initial peer; the
             default N = 4 left a 5th and 6th process (fusion and gateway beside three recorders)
             unable to find each other. 32 jointflow processes per host. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <!-- Shared memory between the processes of one host. One port (one ring of message
           descriptors) per participant, shared by all its readers: 512 descriptors by default,
           a message that finds the ring full is dropped by the sender and must be repaired.
           4096 descriptors hold ~0.25 s of 16 sensors x 1 kHz per reading participant; the
           segment (the sender's pool of message buffers, ~100-200 bytes each here) is sized to
           match. Why it matters: docs/ARCHITECTURE.md ("Overload"). -->
      <transport_descriptor>
        <transport_id>jf_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>

    <!-- One host or a LAN: Fast DDS' builtin transports (SHM between local processes, UDPv4). -->
    <participant profile_name="jointflow">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Never leaves the host: unicast discovery to 127.0.0.1, data over SHM. Integration tests.
         No defaultUnicastLocatorList here: a reader that sets one announces only those locators,
         so a UDP address there sent every data sample over UDP loopback although SHM was listed.
         Without it each reader announces its SHM locator and UDP on 127.0.0.1 (the whitelist);
         a writer on the same host uses SHM (checked by integration.shm_data_path). -->
    <participant profile_name="jointflow_localhost">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>jf_shm</transport_id>
          <transport_id>jf_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- Never leaves the host, and no shared memory: discovery and data over UDP on 127.0.0.1.
         The integration tests run once with each of the two localhost profiles
         (JF_IT_TRANSPORT=udp|shm, tests/integration/harness.py). -->
    <participant profile_name="jointflow_localhost_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>jf_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <!-- jointflow/imu: every sample matters; deep per-sensor history absorbs bursts and covers the
         lockstep in-flight window (lockstep.max_in_flight, 256 by default). -->
    <data_writer profile_name="jointflow_imu_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>128000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_imu_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>128000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/imu_frame: the same policy as jointflow/imu for the frame layout (one sample per
         gateway tick, no key: one instance). 2000 frames cover lockstep's in-flight window. -->
    <data_writer profile_name="jointflow_imu_frame_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_imu_frame_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/angle_frame: the fusion's angles in the frame layout (dds.angle_layout FRAMES, one
         sample per fusion pass, no key: one instance). 256 frames hold at least 256 passes. -->
    <data_writer profile_name="jointflow_angle_frame_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_angle_frame_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/params: the newest parameters per joint; a late joiner gets them at once.
         max_instances sized for many joints (Fast DDS' default is 10). -->
    <data_writer profile_name="jointflow_params_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_params_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/boundary (lockstep): every boundary's update, none replaced or lost.
         KEEP_ALL needs a short heartbeat or a fast writer stalls (~40 samples/s at 3 s). -->
    <data_writer profile_name="jointflow_boundary_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1280000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>20000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_boundary_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1280000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>20000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/angle: one per paired sample, to displays and loggers. -->
    <data_writer profile_name="jointflow_angle_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>128000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_angle_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>128000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/progress (lockstep flow control): the latest position per consumer and joint. -->
    <data_writer profile_name="jointflow_progress_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_progress_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- jointflow/command (re-zero requests, key joint_id) and jointflow/command_result (the fusion's
         answers): commands VOLATILE, so a fusion started later never applies an old one; answers
         TRANSIENT_LOCAL, so a sender the fusion matches late still gets its answer (by command_id). -->
    <data_writer profile_name="jointflow_command_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_command_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>
    <data_writer profile_name="jointflow_command_result_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="jointflow_command_result_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
