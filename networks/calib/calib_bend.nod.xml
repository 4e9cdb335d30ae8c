<?xml version="1.0" encoding="UTF-8"?>
<!-- Calibration road with a bend: three lanes, 80 m straight, a 90 deg left bend of 60 m
     radius (94 m of arc), 60 m straight; the bare stretch (k) drives 50 m of straight, the
     bend, and a few metres after it. -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="north" x="140" y="120"/>
</nodes>
