<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 4: static; buildings on both sides, then a 160 m feature-poor stretch (ground, a few trees), then buildings again. -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="east" x="420" y="0"/>
</nodes>
