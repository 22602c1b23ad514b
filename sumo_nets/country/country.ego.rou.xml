<?xml version="1.0" encoding="UTF-8"?>
<!-- The default route of the ego in the country: the whole main road eastbound (about 5.8 km) through the village,
     over its signalised crossing and past the T junction. The traffic tool gives this route to the ego unless its
     parameter ego_route names others; gen_ego_path.py turns it into the lane-centre path the scripted ego drives. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <route id="ego" edges="main_e0 main_e1 main_e2 main_e3 main_e4 main_e5 main_e6 main_e7 main_e8"/>
</routes>
