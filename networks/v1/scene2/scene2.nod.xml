<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 2: a three-lane road bending 60 degrees to the left (radius 160 m). -->
<nodes>
    <node id="a" x="0" y="0"/>
    <node id="b" x="80" y="0"/>
    <node id="c" x="218.564" y="80.000"/>
    <node id="d" x="288.564" y="201.244"/>
</nodes>
