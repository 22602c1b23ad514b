<?xml version="1.0" encoding="UTF-8"?>
<!-- West-east is the main road (priority 2, two lanes eastbound); the north arm is for buses only. -->
<edges>
    <edge id="w_c" from="w" to="c" numLanes="2" width="3.5" speed="13.89" priority="2"/>
    <edge id="c_e" from="c" to="e" numLanes="2" width="3.5" speed="13.89" priority="2"/>
    <edge id="e_c" from="e" to="c" numLanes="1" width="3.5" speed="13.89" priority="2"/>
    <edge id="c_w" from="c" to="w" numLanes="1" width="3.5" speed="13.89" priority="2"/>
    <edge id="s_c" from="s" to="c" numLanes="1" width="3.25" speed="8.33" priority="1"/>
    <edge id="c_s" from="c" to="s" numLanes="1" width="3.25" speed="8.33" priority="1"/>
    <edge id="n_c" from="n" to="c" numLanes="1" width="3.25" speed="8.33" priority="1" allow="bus"/>
    <edge id="c_n" from="c" to="n" numLanes="1" width="3.25" speed="8.33" priority="1" allow="bus"/>
</edges>
