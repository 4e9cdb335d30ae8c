<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 1: static; buildings on the left for the first half, on the right for the second. -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="east" x="300" y="0"/>
</nodes>
