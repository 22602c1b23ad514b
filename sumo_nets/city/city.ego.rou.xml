<?xml version="1.0" encoding="UTF-8"?>
<!-- The default route of the ego in the city (2.4 km): east through the 30 km/h district (right-before-left
     junctions n1_5, n2_5), straight over the signalised arterial crossing n3_5, on the 50 km/h priority street to the
     signal n7_5, right onto the arterial, left at the signalised arterial crossing n7_3 and east to the city edge.
     The traffic tool gives this route to the ego unless its parameter ego_route names others; gen_ego_path.py turns
     it into the lane-centre path the scripted ego drives. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <route id="ego" edges="n0_5-n1_5 n1_5-n2_5 n2_5-n3_5 n3_5-n4_5 n4_5-n5_5 n5_5-n6_5 n6_5-n7_5 n7_5-n7_4 n7_4-n7_3 n7_3-n8_3 n8_3-n9_3 n9_3-n10_3"/>
</routes>
