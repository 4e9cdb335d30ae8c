<?xml version="1.0" encoding="UTF-8"?>
<!-- Calibration road: straight, three lanes, 280 m. -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="east" x="280" y="0"/>
</nodes>
