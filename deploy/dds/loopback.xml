<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS config for tests and single-machine runs: everything stays on
     the loopback interface, discovery by unicast to 127.0.0.1 (no multicast).
     Select it with CYCLONEDDS_URI=file://<repo>/deploy/dds/loopback.xml. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Unicast discovery probes one port per index: enough for every
           service of a full system plus tools on one host. -->
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- Camera frames and clouds are large: a bigger socket buffer avoids
           fragment loss and retransmit stalls on loopback. -->
      <SocketReceiveBufferSize min="default" max="8MB"/>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
