<?xml version="1.0" encoding="UTF-8"?>
<!-- Vehicle types of every network (docs/sumo-nets.md). The demand (gen_demand.py) draws the background types from a
     per-network mix; "ego" is the type of the vehicle the traffic tool moves from the FMI inputs. Parameters follow
     SUMO's class defaults, with a driver imperfection (sigma) and a spread of desired speeds (speedFactor). -->
<additional xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/additional_file.xsd">
    <vType id="car" vClass="passenger" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5"
           emergencyDecel="9.0" sigma="0.5" tau="1.0" maxSpeed="50" speedFactor="normc(1.0,0.1,0.7,1.3)"
           latAlignment="center" color="0.85,0.85,0.2"/>
    <vType id="truck" vClass="truck" length="12.0" width="2.5" minGap="3.0" accel="1.1" decel="4.0"
           emergencyDecel="7.0" sigma="0.5" tau="1.5" maxSpeed="25" speedFactor="normc(1.0,0.05,0.8,1.1)"
           latAlignment="center" color="0.3,0.45,0.8"/>
    <vType id="bus" vClass="bus" length="12.0" width="2.55" minGap="3.0" accel="1.2" decel="4.0"
           emergencyDecel="7.0" sigma="0.5" tau="1.5" maxSpeed="22" speedFactor="normc(1.0,0.05,0.8,1.1)"
           latAlignment="center" color="0.9,0.5,0.1"/>
    <vType id="motorcycle" vClass="motorcycle" length="2.2" width="0.8" minGap="2.0" accel="4.0" decel="7.0"
           emergencyDecel="10.0" sigma="0.5" tau="0.9" maxSpeed="50" speedFactor="normc(1.05,0.1,0.8,1.4)"
           latAlignment="arbitrary" color="0.6,0.2,0.6"/>
    <vType id="bicycle" vClass="bicycle" length="1.6" width="0.65" minGap="0.5" accel="1.2" decel="3.0"
           emergencyDecel="7.0" sigma="0.5" tau="1.0" maxSpeed="6.0" speedFactor="normc(1.0,0.1,0.6,1.3)"
           latAlignment="right" color="0.2,0.7,0.3"/>
    <!-- The ego: placed every traffic step by moveToXY; these values only matter to what SUMO infers about it
         (its length and width for the others' gaps, minGap 0 so that leader gaps are bumper to bumper). -->
    <vType id="ego" vClass="passenger" length="4.6" width="1.85" minGap="0" accel="3.0" decel="6.0"
           emergencyDecel="9.0" sigma="0" speedFactor="1" maxSpeed="70" color="1,0,0"/>
</additional>
