<?xml version="1.0" encoding="UTF-8" ?>
<!-- Pivot across two hosts (or two network namespaces), unicast only: each side binds to its
     own address and discovers the other side by unicast. Set before starting any service:
       PIVOT_DDS_ADDRESS  this host's address on the link (e.g. 10.77.0.1)
       PIVOT_DDS_PEER     the other host's address      (e.g. 10.77.0.2)
       PIVOT_DDS_PEER2    a third host's, if any (pivot up --standby-host: plant, lane a, lane b)
     and CYCLONEDDS_URI=file://.../deploy/dds/unicast.xml. Both hosts use the same domain id.
     Cyclone expands ${...} from the environment. See docs/operations.md, "Two hosts". -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="${PIVOT_DDS_ADDRESS}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${PIVOT_DDS_ADDRESS}"/>
        <Peer address="${PIVOT_DDS_PEER}"/>
        <Peer address="${PIVOT_DDS_PEER2:-${PIVOT_DDS_PEER}}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
