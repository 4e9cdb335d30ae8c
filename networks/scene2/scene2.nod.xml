<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="a" x="0.00" y="0.00"/>
    <node id="b" x="277.97" y="217.17"/>
</nodes>
