<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <!-- deploy/dds/loopback.xml plus Cyclone's shared memory (iceoryx): samples of fixed-size
       types (SensorState, RobotState, GaitReference, MpcDiagnostics) between processes on
       this host go through RouDi's shared memory; the rest (JointCommand, GroundTruth,
       ServiceStatus: they carry strings) and discovery stay on loopback UDP. `pivot up --shm`
       starts iox-roudi. Not with DDS Security: shared memory bypasses its access control
       and encryption (docs/performance.md). -->
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>
  </Domain>
</CycloneDDS>
