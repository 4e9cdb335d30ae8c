<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="a" x="0.00" y="0.00"/>
    <node id="b" x="329.10" y="0.00"/>
</nodes>
