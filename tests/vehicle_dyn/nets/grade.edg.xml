<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="up" from="w" to="e" numLanes="1" width="3.5" speed="27.78"/>
    <edge id="down" from="e" to="w" numLanes="1" width="3.5" speed="27.78"/>
</edges>
