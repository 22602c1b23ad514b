<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22 08:06:33.299227 by randomTrips.py UNKNOWN
<configuration>
    <begin value="0"/>
    <end value="230"/>
    <fringe-factor value="10"/>
    <net-file value="/tmp/own2/small_town_none/scenario/small_town.net.xml"/>
    <period value="6.0"/>
    <trip-attributes value="departLane=&quot;best&quot; departSpeed=&quot;max&quot;"/>
    <output-trip-file value="/tmp/own2/small_town_none/scenario/small_town.trips.xml"/>
    <prefix value="bg"/>
    <validate value="True"/>
    <vehicle-class value="passenger"/>
</configuration>
-->

<!-- generated on 2026-12-22 08:06:33 by Eclipse SUMO duarouter Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="/tmp/own2/small_town_none/scenario/small_town.net.xml"/>
        <route-files value="/tmp/own2/small_town_none/scenario/small_town.trips.xml"/>
    </input>

    <output>
        <output-file value="routes.rou.xml"/>
        <alternatives-output value="NUL"/>
    </output>

    <time>
        <begin value="0"/>
        <end value="230"/>
    </time>

    <report>
        <no-warnings value="true"/>
        <ignore-errors value="true"/>
        <no-step-log value="true"/>
    </report>

</configuration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="bg_passenger" vClass="passenger"/>
    <vehicle id="bg0" type="bg_passenger" depart="0.00" departLane="best" departSpeed="max">
        <route edges="1001#0 -1000#0"/>
    </vehicle>
    <vehicle id="bg1" type="bg_passenger" depart="6.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg2" type="bg_passenger" depart="12.00" departLane="best" departSpeed="max">
        <route edges="1005#0 1005#1 1002 1003"/>
    </vehicle>
    <vehicle id="bg3" type="bg_passenger" depart="18.00" departLane="best" departSpeed="max">
        <route edges="1007#0 -1001#1 -1000#0"/>
    </vehicle>
    <vehicle id="bg4" type="bg_passenger" depart="24.00" departLane="best" departSpeed="max">
        <route edges="-1007#3 -1008 -1000#2 -1000#1 -1000#0"/>
    </vehicle>
    <vehicle id="bg5" type="bg_passenger" depart="30.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 -1005#2 1002 1000#2"/>
    </vehicle>
    <vehicle id="bg6" type="bg_passenger" depart="36.00" departLane="best" departSpeed="max">
        <route edges="-1000#3 -1006 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg7" type="bg_passenger" depart="42.00" departLane="best" departSpeed="max">
        <route edges="1001#1 1007#1 1007#2 -1008 1000#3"/>
    </vehicle>
    <vehicle id="bg8" type="bg_passenger" depart="48.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 1006 1000#3"/>
    </vehicle>
    <vehicle id="bg9" type="bg_passenger" depart="54.00" departLane="best" departSpeed="max">
        <route edges="1005#0 1001#0 -1000#0"/>
    </vehicle>
    <vehicle id="bg10" type="bg_passenger" depart="60.00" departLane="best" departSpeed="max">
        <route edges="1005#0 1005#1"/>
    </vehicle>
    <vehicle id="bg11" type="bg_passenger" depart="66.00" departLane="best" departSpeed="max">
        <route edges="-1007#1 -1001#1"/>
    </vehicle>
    <vehicle id="bg12" type="bg_passenger" depart="72.00" departLane="best" departSpeed="max">
        <route edges="1007#0 -1001#1 1000#1 1003 1004 -1007#1 -1007#0"/>
    </vehicle>
    <vehicle id="bg13" type="bg_passenger" depart="78.00" departLane="best" departSpeed="max">
        <route edges="-1000#3 -1000#2 -1000#1 -1000#0"/>
    </vehicle>
    <vehicle id="bg14" type="bg_passenger" depart="84.00" departLane="best" departSpeed="max">
        <route edges="1007#0 -1001#1 1000#1 1000#2 1000#3"/>
    </vehicle>
    <vehicle id="bg15" type="bg_passenger" depart="90.00" departLane="best" departSpeed="max">
        <route edges="1005#0 1005#1 1005#2 1005#3"/>
    </vehicle>
    <vehicle id="bg16" type="bg_passenger" depart="96.00" departLane="best" departSpeed="max">
        <route edges="1000#0 1000#1 1000#2 1008 1007#3"/>
    </vehicle>
    <vehicle id="bg17" type="bg_passenger" depart="102.00" departLane="best" departSpeed="max">
        <route edges="-1007#3 -1008 1000#3"/>
    </vehicle>
    <vehicle id="bg18" type="bg_passenger" depart="108.00" departLane="best" departSpeed="max">
        <route edges="1005#2 1006 1000#3"/>
    </vehicle>
    <vehicle id="bg19" type="bg_passenger" depart="114.00" departLane="best" departSpeed="max">
        <route edges="1007#0 -1001#1 1000#1 1000#2 1000#3"/>
    </vehicle>
    <vehicle id="bg20" type="bg_passenger" depart="120.00" departLane="best" departSpeed="max">
        <route edges="1005#0 1001#0 -1000#0"/>
    </vehicle>
    <vehicle id="bg21" type="bg_passenger" depart="126.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg22" type="bg_passenger" depart="132.00" departLane="best" departSpeed="max">
        <route edges="-1000#3 -1006 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg23" type="bg_passenger" depart="138.00" departLane="best" departSpeed="max">
        <route edges="-1000#3 -1006 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg24" type="bg_passenger" depart="144.00" departLane="best" departSpeed="max">
        <route edges="1001#0 1001#1 -1007#0"/>
    </vehicle>
    <vehicle id="bg25" type="bg_passenger" depart="150.00" departLane="best" departSpeed="max">
        <route edges="-1007#3 -1008 -1006 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg26" type="bg_passenger" depart="156.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 1006 1008 1007#3"/>
    </vehicle>
    <vehicle id="bg27" type="bg_passenger" depart="162.00" departLane="best" departSpeed="max">
        <route edges="1001#1 1007#1 1007#2 -1008 1000#3"/>
    </vehicle>
    <vehicle id="bg28" type="bg_passenger" depart="168.00" departLane="best" departSpeed="max">
        <route edges="-1002 1005#2 1005#3"/>
    </vehicle>
    <vehicle id="bg29" type="bg_passenger" depart="174.00" departLane="best" departSpeed="max">
        <route edges="-1001#1 1000#1 1003 1004 -1007#1 -1007#0"/>
    </vehicle>
    <vehicle id="bg30" type="bg_passenger" depart="180.00" departLane="best" departSpeed="max">
        <route edges="1008 -1007#2 -1007#1 -1001#1 1000#1 -1002 -1005#1 1001#0"/>
    </vehicle>
    <vehicle id="bg31" type="bg_passenger" depart="186.00" departLane="best" departSpeed="max">
        <route edges="1000#0 1000#1 1003 1004"/>
    </vehicle>
    <vehicle id="bg32" type="bg_passenger" depart="192.00" departLane="best" departSpeed="max">
        <route edges="1006 -1000#2 -1002 1005#2 1005#3"/>
    </vehicle>
    <vehicle id="bg33" type="bg_passenger" depart="198.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 -1005#2 1002 -1000#1 -1000#0"/>
    </vehicle>
    <vehicle id="bg34" type="bg_passenger" depart="204.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 -1005#2 -1005#1 -1005#0"/>
    </vehicle>
    <vehicle id="bg35" type="bg_passenger" depart="210.00" departLane="best" departSpeed="max">
        <route edges="-1005#3 1006 1008 1007#3"/>
    </vehicle>
    <vehicle id="bg36" type="bg_passenger" depart="216.00" departLane="best" departSpeed="max">
        <route edges="1007#0 -1001#1 1000#1 1000#2 -1006 -1005#2"/>
    </vehicle>
    <vehicle id="bg37" type="bg_passenger" depart="222.00" departLane="best" departSpeed="max">
        <route edges="1002 1003 1004 -1007#1 -1007#0"/>
    </vehicle>
    <vehicle id="bg38" type="bg_passenger" depart="228.00" departLane="best" departSpeed="max">
        <route edges="1007#0 -1001#1 1000#1 1003 1004 -1007#1"/>
    </vehicle>
</routes>
