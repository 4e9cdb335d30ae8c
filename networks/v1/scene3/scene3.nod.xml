<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 3: a straight three-lane one-way road, 320 m. -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="east" x="320" y="0"/>
</nodes>
