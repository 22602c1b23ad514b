<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="east" from="w" to="e" numLanes="2" width="3.5" speed="27.78"/>
    <edge id="west" from="e" to="w" numLanes="1" width="3.25" speed="27.78"/>
</edges>
