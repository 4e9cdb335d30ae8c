<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="main" from="west" to="east" numLanes="3" speed="13.89" width="3.5" spreadType="center"/>
</edges>
