<?xml version="1.0" encoding="UTF-8"?>
<!-- Two lanes of 3.25 m each way at 50 km/h; the north side ne-nw at 30 km/h. -->
<edges>
    <edge id="w0_sw" from="w0" to="sw" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="sw_w0" from="sw" to="w0" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="sw_se" from="sw" to="se" numLanes="2" width="3.25" speed="13.89" priority="3"/>
    <edge id="se_sw" from="se" to="sw" numLanes="2" width="3.25" speed="13.89" priority="3"/>
    <edge id="se_ne" from="se" to="ne" numLanes="2" width="3.25" speed="13.89" priority="3"/>
    <edge id="ne_se" from="ne" to="se" numLanes="2" width="3.25" speed="13.89" priority="3"/>
    <edge id="ne_nw" from="ne" to="nw" numLanes="2" width="3.25" speed="8.33" priority="3"/>
    <edge id="nw_ne" from="nw" to="ne" numLanes="2" width="3.25" speed="8.33" priority="3"/>
    <edge id="nw_sw" from="nw" to="sw" numLanes="2" width="3.25" speed="13.89" priority="3"/>
    <edge id="sw_nw" from="sw" to="nw" numLanes="2" width="3.25" speed="13.89" priority="3"/>
    <edge id="se_s0" from="se" to="s0" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="s0_se" from="s0" to="se" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="ne_e0" from="ne" to="e0" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="e0_ne" from="e0" to="ne" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="nw_n0" from="nw" to="n0" numLanes="2" width="3.25" speed="13.89" priority="2"/>
    <edge id="n0_nw" from="n0" to="nw" numLanes="2" width="3.25" speed="13.89" priority="2"/>
</edges>
