<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 5: four lanes; buildings on the left, a wood on the right, with gaps on both sides. -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="east" x="480" y="0"/>
</nodes>
