<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="TankerSlosh"
  guid="{4ddd8c9f-642b-cdbf-ed4b-a352e96f9769}"
  description="Rollover physics of a partially filled tank truck: yaw-roll-slosh vehicle with a trammel-pendulum liquid"
  generationTool="tanker-slosh 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="10">
  <ModelExchange
    modelIdentifier="TankerSlosh"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <CoSimulation
    modelIdentifier="TankerSlosh"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N/rad"><BaseUnit kg="1" m="1" s="-2" rad="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="vehicle" value="1" description="yaw-roll-slosh truck driven by steer (road-wheel angle = steer / steering_ratio)"/>
        <Item name="roll_plane" value="2" description="roll and slosh of the sprung body driven by the input a_y; no yaw or sideslip"/>
        <Item name="tank" value="3" description="slosh in a tank that does not roll, driven by the input a_y"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PendulumSource">
      <Enumeration>
        <Item name="paper" value="1" description="the paper&apos;s eq (39) fit, valid for height fill 0.4-0.9 and a/b 1-2"/>
        <Item name="modal" value="2" description="first antisymmetric mode of linear potential sloshing (finite elements), any fill"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LiquidModel">
      <Enumeration>
        <Item name="sloshing" value="1" description="the tank vehicle: fixed liquid mass plus a trammel pendulum (slosh degree of freedom)"/>
        <Item name="rigid" value="2" description="the ordinary truck: all liquid rigid at its static centroid, no slosh degree of freedom (tanker simulate --liquid rigid)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Tank">
      <Enumeration>
        <Item name="T1" value="1" description="paper tank T1 (Table 1): area 2.4 m2, a/b = 1 (circle)"/>
        <Item name="T2" value="2" description="paper tank T2 (Table 1): area 2.4 m2, a/b = 1.25"/>
        <Item name="T3" value="3" description="paper tank T3 (Table 1): area 2.4 m2, a/b = 1.5"/>
        <Item name="T4" value="4" description="paper tank T4 (Table 1): area 2.4 m2, a/b = 1.75"/>
        <Item name="T5" value="5" description="paper tank T5 (Table 1): area 2.4 m2, a/b = 2"/>
        <Item name="custom" value="6" description="use tank_half_width and tank_half_height (default T3&apos;s axes)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Vehicle">
      <Enumeration>
        <Item name="single_unit" value="1" description="the single-unit tank truck (docs/model.md section 5; parameters vehicle.*, defaults from preset)"/>
        <Item name="tractor_semitrailer" value="2" description="the tractor tank-semitrailer (docs/model.md section 8; the semitrailer of preset, four compartments)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CompartmentFills">
      <Enumeration>
        <Item name="common" value="1" description="every compartment follows the input fill"/>
        <Item name="individual" value="2" description="compartment k follows the input fill_k (tractor_semitrailer; the single unit&apos;s one tank follows fill)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Preset">
      <Enumeration>
        <Item name="paper" value="1" description="the paper&apos;s Table 3 truck and Table 2 tractor-semitrailer (docs/model.md sections 3, 5, 8.7)"/>
        <Item name="typical" value="2" description="published class data composed by a rule fixed in advance (docs/model.md section 8.10)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Contact">
      <Enumeration>
        <Item name="bilateral" value="1" description="the ground pulls as well as pushes (section 5&apos;s model): the results stop being physical at the first wheel lift, where valid turns false"/>
        <Item name="unilateral" value="2" description="tyres that cannot pull (single_unit, Co-Simulation only: a hybrid with a phase and a degree of freedom of its own, which Model Exchange refuses): once a side is unloaded the unit pivots about its outer contact (docs/model.md 11.2); valid stays true through the lift"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Tyres">
      <Enumeration>
        <Item name="linear" value="1" description="C alpha per axle (vehicle.*_cornering_stiffness): no load sensitivity, no friction limit"/>
        <Item name="magic_formula" value="2" description="the 315/80 R22.5 truck tyre&apos;s pure-slip Magic Formula with load sensitivity and the friction road_friction (single_unit; Co-Simulation, and Model Exchange with contact = bilateral; docs/model.md 11.1)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: rejected calls and values, integration failures"/>
    <Category name="logStatusWarning" description="Warnings, logged whatever the debug setting: values past a warning limit, loss of validity, wheel lift, extrapolated pendulum fit, early end by stop_on_wheel_lift"/>
    <Category name="logEvents" description="Events: wheel lift, ignored experiment settings"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable
      name="a_y"
      valueReference="0"
      description="Lateral acceleration of the tank (modes roll_plane and tank; ignored in mode vehicle)"
      causality="input"
      variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="steer"
      valueReference="1"
      description="Steer input; road-wheel angle = steer / steering_ratio (mode vehicle; ignored otherwise)"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="fill"
      valueReference="2"
      description="Liquid volume fraction of the tank, 0..1 (tractor_semitrailer: of every compartment when compartment_fills = common; ignored when individual)"
      causality="input"
      variability="continuous">
      <Real unit="1" min="0.0" max="1.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="roll_angle"
      valueReference="3"
      description="Sprung-mass roll angle phi (tractor_semitrailer: semitrailer sprung roll th_s3)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="pendulum_angle"
      valueReference="4"
      description="Trammel pendulum angle theta, 0 at rest: where the sloshing mass m_p sits on its elliptic path (semi-axes a_p, b_p), not the free-surface tilt; in a steady turn tan(theta) = (a/b) a_y/g, the surface tilting by atan(a_y/g) (tractor_semitrailer: pendulum_angle_1, the front compartment&apos;s)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="slosh_force"
      valueReference="5"
      description="Lateral slosh force of the liquid on the tank F_Y (tractor_semitrailer: summed over the compartments)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="slosh_force_vertical"
      valueReference="6"
      description="Vertical force of the liquid on the tank F_Z (includes its weight) (tractor_semitrailer: all compartments: the fixed masses&apos; weight and the balls&apos; m_p (G + a_Z))"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="slosh_moment"
      valueReference="7"
      description="Liquid roll moment about the tank&apos;s lowest point (tractor_semitrailer: summed over the compartments)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="lateral_acceleration"
      valueReference="8"
      description="Lateral acceleration: vehicle a_y in mode vehicle, else the input a_y (tractor_semitrailer: the tractor&apos;s)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="yaw_rate"
      valueReference="9"
      description="Yaw rate r (tractor_semitrailer: the tractor&apos;s r_1)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="sideslip"
      valueReference="10"
      description="Sideslip angle beta (tractor_semitrailer: the tractor&apos;s v_1 / V)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="roll_rate"
      valueReference="11"
      description="Roll rate phi&apos; (tractor_semitrailer: the semitrailer&apos;s th_s3&apos;)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="pendulum_rate"
      valueReference="12"
      description="Pendulum rate theta&apos; (tractor_semitrailer: the front compartment&apos;s)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="load_transfer_ratio"
      valueReference="13"
      description="Load-transfer ratio LTR = (F_zR - F_zL) / sum F_z (+-1: the wheels of one side carry nothing); in mode tank, that of a truck without suspension roll loaded by the liquid and the prescribed a_y (tractor_semitrailer: the axle-group value of largest magnitude)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="wheel_lift"
      valueReference="14"
      description="Wheel lift: abs(load_transfer_ratio) &gt;= 1 (tractor_semitrailer: on any axle group)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="slosh_frequency"
      valueReference="15"
      description="Linear slosh natural frequency at the current fill (0 without a slosh degree of freedom) (tractor_semitrailer: the front compartment&apos;s)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="mode"
      valueReference="16"
      description="Operating mode: vehicle, roll_plane or tank"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Mode" start="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="tank_half_width"
      valueReference="17"
      description="Tank horizontal semi-axis a (&gt; 0; default tank T3; used when tank = custom)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="1.0704744696916626"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="tank_half_height"
      valueReference="18"
      description="Tank vertical semi-axis b (&gt; 0; default tank T3; used when tank = custom)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.7136496464611084"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="tank_length"
      valueReference="19"
      description="Tank length L (&gt; 0; single_unit only: the semitrailer&apos;s tank is semitrailer.tank_length)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="5.3"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="liquid_density"
      valueReference="20"
      description="Liquid density rho (&gt; 0)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg/m3" min="0.0" start="1000.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="pendulum_source"
      valueReference="21"
      description="Source of the trammel-pendulum parameters"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="PendulumSource" start="1"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="slosh_damping_ratio"
      valueReference="22"
      description="Slosh damping ratio zeta (&gt;= 0): c_theta = 2 zeta omega m_p a_p^2"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="speed"
      valueReference="23"
      description="Forward speed V (&gt; 0 in mode vehicle, &gt;= 0 otherwise)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="steering_ratio"
      valueReference="24"
      description="Steering ratio: road-wheel angle = steer / steering_ratio (&gt; 0)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="stop_on_wheel_lift"
      valueReference="25"
      description="When true, a step that reaches abs(load_transfer_ratio) &gt;= 1 returns fmi2Discard and the FMU asks to terminate"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="vehicle.sprung_mass"
      valueReference="26"
      description="Sprung mass m_s (&gt; 0); its CG is at the tank bottom (single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="5240.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="vehicle.unsprung_mass"
      valueReference="27"
      description="Unsprung mass m_u (&gt;= 0); it does not roll (single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="1565.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="vehicle.front_axle_distance"
      valueReference="28"
      description="Distance from the CG to the front axle l_f (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="vehicle.rear_axle_distance"
      valueReference="29"
      description="Distance from the CG to the rear axle l_r (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="vehicle.roll_inertia"
      valueReference="30"
      description="Roll inertia of the sprung mass about its CG I_x (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="2251.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="vehicle.roll_yaw_inertia"
      valueReference="31"
      description="Roll-yaw product of inertia I_xz (finite; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" start="1919.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="vehicle.yaw_inertia"
      valueReference="32"
      description="Yaw inertia I_z without the liquid (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="41823.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="vehicle.roll_stiffness"
      valueReference="33"
      description="Total suspension roll stiffness k_phi (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="342000.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="vehicle.roll_damping"
      valueReference="34"
      description="Total suspension roll damping c_phi (&gt;= 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="6950.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="vehicle.sprung_cg_height"
      valueReference="35"
      description="Height of the sprung CG (tank bottom) above the roll axis h_s (&gt;= 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.45"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="vehicle.roll_axis_height"
      valueReference="36"
      description="Height of the roll axis above ground h_R (&gt;= 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="vehicle.unsprung_cg_height"
      valueReference="37"
      description="Height of the unsprung CG above ground h_u (&gt;= 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="vehicle.track_width"
      valueReference="38"
      description="Track width T (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="1.86"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="vehicle.front_cornering_stiffness"
      valueReference="39"
      description="Front axle cornering stiffness C_f (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N/rad" min="0.0" start="300000.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="vehicle.rear_cornering_stiffness"
      valueReference="40"
      description="Rear axle cornering stiffness C_r (&gt; 0; single_unit only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N/rad" min="0.0" start="600000.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="solver.tolerance"
      valueReference="41"
      description="Relative tolerance per step of the internal Runge-Kutta solver (RK4(3) for communication steps of up to 5 ms, Dormand-Prince 5(4) beyond), in [1e-14, 1e-2]"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="1e-14" max="0.01" start="1e-8"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="solver.max_step"
      valueReference="42"
      description="Largest internal solver step (&gt; 0)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="liquid"
      valueReference="43"
      description="Liquid model: sloshing (the tank vehicle) or rigid (the ordinary truck, liquid frozen at its static centroid)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="LiquidModel" start="1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="tank"
      valueReference="44"
      description="Tank cross-section: a paper tank T1..T5 (Table 1; its axes override tank_half_width/tank_half_height) or custom (use them)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Tank" start="6"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="valid"
      valueReference="45"
      description="False while the model is outside its range of validity (a wheel lifted; roll, pendulum or tyre slip angle beyond its limit, docs/limits.md): results past that point are not physical (tractor_semitrailer: the same limits on every axle group, sprung body and compartment)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="der(sideslip)"
      valueReference="46"
      description="Derivative of the sideslip angle beta (tractor_semitrailer: v_1&apos; / V)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="11"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="der(yaw_rate)"
      valueReference="47"
      description="Yaw acceleration r&apos; (tractor_semitrailer: the tractor&apos;s r_1&apos;)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="10"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="der(roll_angle)"
      valueReference="48"
      description="Derivative of the roll angle (= roll_rate; tractor_semitrailer: th_s3&apos;)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="4"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable
      name="der(roll_rate)"
      valueReference="49"
      description="Roll acceleration phi&apos;&apos; (tractor_semitrailer: the semitrailer&apos;s th_s3&apos;&apos;)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="12"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable
      name="der(pendulum_angle)"
      valueReference="50"
      description="Derivative of the pendulum angle (= pendulum_rate; tractor_semitrailer: compartment 1&apos;s)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="5"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable
      name="der(pendulum_rate)"
      valueReference="51"
      description="Pendulum acceleration theta&apos;&apos; (tractor_semitrailer: compartment 1&apos;s)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="13"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable
      name="vehicle"
      valueReference="52"
      description="Vehicle: single_unit (the truck of parameters vehicle.* and tank_length) or tractor_semitrailer (the tractor-semitrailer of parameters tractor.* and semitrailer.*, its tank in four compartments); defaults from preset. Of the other parameters both use mode, liquid, pendulum_source, tank, tank_half_width, tank_half_height, liquid_density, slosh_damping_ratio, speed, steering_ratio and solver.*; a parameter set that the chosen vehicle does not use is named ignored once at the end of initialization (logEvents)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Vehicle" start="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable
      name="compartment_fills"
      valueReference="53"
      description="Tractor_semitrailer: common (every compartment follows fill) or individual (compartment k follows fill_k); the single unit&apos;s one tank follows fill"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="CompartmentFills" start="1"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable
      name="fill_1"
      valueReference="54"
      description="Liquid volume fraction of compartment 1 (front), 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"
      causality="input"
      variability="continuous">
      <Real unit="1" min="0.0" max="1.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable
      name="fill_2"
      valueReference="55"
      description="Liquid volume fraction of compartment 2, 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"
      causality="input"
      variability="continuous">
      <Real unit="1" min="0.0" max="1.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable
      name="fill_3"
      valueReference="56"
      description="Liquid volume fraction of compartment 3, 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"
      causality="input"
      variability="continuous">
      <Real unit="1" min="0.0" max="1.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable
      name="fill_4"
      valueReference="57"
      description="Liquid volume fraction of compartment 4 (rear), 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"
      causality="input"
      variability="continuous">
      <Real unit="1" min="0.0" max="1.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable
      name="roll_angle_1"
      valueReference="58"
      description="Sprung roll angle th_s1 of the tractor front (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable
      name="roll_angle_2"
      valueReference="59"
      description="Sprung roll angle th_s2 of the tractor rear (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable
      name="roll_angle_3"
      valueReference="60"
      description="Sprung roll angle th_s3 of the semitrailer (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable
      name="unsprung_roll_angle_1"
      valueReference="61"
      description="Unsprung roll angle th_u1 of the steer axle (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable
      name="unsprung_roll_angle_2"
      valueReference="62"
      description="Unsprung roll angle th_u2 of the drive axles (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable
      name="unsprung_roll_angle_3"
      valueReference="63"
      description="Unsprung roll angle th_u3 of the semitrailer axles (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable
      name="load_transfer_ratio_1"
      valueReference="64"
      description="Load-transfer ratio of the steer axle, k_t1 th_u1 / (W_1 T_1 / 2) limited to [-1, 1] (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable
      name="load_transfer_ratio_2"
      valueReference="65"
      description="Load-transfer ratio of the drive axles, k_t2 th_u2 / (W_2 T_2 / 2) limited to [-1, 1] (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable
      name="load_transfer_ratio_3"
      valueReference="66"
      description="Load-transfer ratio of the semitrailer axles, k_t3 th_u3 / (W_3 T_3 / 2) limited to [-1, 1] (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable
      name="articulation_angle"
      valueReference="67"
      description="Articulation angle Gamma = psi_1 - psi_2 (&gt; 0 in a steady left turn) (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable
      name="trailer_lateral_acceleration"
      valueReference="68"
      description="Lateral acceleration of the semitrailer&apos;s centre of mass (the input a_y outside mode vehicle) (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable
      name="trailer_yaw_rate"
      valueReference="69"
      description="Semitrailer yaw rate r_1 - Gamma&apos; (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable
      name="pendulum_angle_1"
      valueReference="70"
      description="Trammel pendulum angle of compartment 1 (front) (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable
      name="pendulum_angle_2"
      valueReference="71"
      description="Trammel pendulum angle of compartment 2 (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable
      name="pendulum_angle_3"
      valueReference="72"
      description="Trammel pendulum angle of compartment 3 (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable
      name="pendulum_angle_4"
      valueReference="73"
      description="Trammel pendulum angle of compartment 4 (rear) (tractor_semitrailer only; single_unit: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable
      name="articulation_rate"
      valueReference="74"
      description="Articulation rate Gamma&apos; (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable
      name="roll_rate_1"
      valueReference="75"
      description="Sprung roll rate th_s1&apos; of the tractor front (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable
      name="roll_rate_2"
      valueReference="76"
      description="Sprung roll rate th_s2&apos; of the tractor rear (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable
      name="unsprung_roll_rate_1"
      valueReference="77"
      description="Unsprung roll rate th_u1&apos; of the steer axle (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable
      name="unsprung_roll_rate_2"
      valueReference="78"
      description="Unsprung roll rate th_u2&apos; of the drive axles (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable
      name="unsprung_roll_rate_3"
      valueReference="79"
      description="Unsprung roll rate th_u3&apos; of the semitrailer axles (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable
      name="pendulum_rate_2"
      valueReference="80"
      description="Trammel pendulum rate of compartment 2 (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable
      name="pendulum_rate_3"
      valueReference="81"
      description="Trammel pendulum rate of compartment 3 (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable
      name="pendulum_rate_4"
      valueReference="82"
      description="Trammel pendulum rate of compartment 4 (rear) (tractor_semitrailer only; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable
      name="der(articulation_rate)"
      valueReference="83"
      description="Articulation acceleration Gamma&apos;&apos; (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="75"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable
      name="der(roll_rate_1)"
      valueReference="84"
      description="Sprung roll acceleration th_s1&apos;&apos; (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="76"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable
      name="der(roll_rate_2)"
      valueReference="85"
      description="Sprung roll acceleration th_s2&apos;&apos; (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="77"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable
      name="der(unsprung_roll_rate_1)"
      valueReference="86"
      description="Unsprung roll acceleration th_u1&apos;&apos; (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="78"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable
      name="der(unsprung_roll_rate_2)"
      valueReference="87"
      description="Unsprung roll acceleration th_u2&apos;&apos; (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="79"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable
      name="der(unsprung_roll_rate_3)"
      valueReference="88"
      description="Unsprung roll acceleration th_u3&apos;&apos; (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="80"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable
      name="der(pendulum_rate_2)"
      valueReference="89"
      description="Pendulum acceleration of compartment 2 (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="81"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable
      name="der(pendulum_rate_3)"
      valueReference="90"
      description="Pendulum acceleration of compartment 3 (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="82"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable
      name="der(pendulum_rate_4)"
      valueReference="91"
      description="Pendulum acceleration of compartment 4 (tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2" derivative="83"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable
      name="der(articulation_angle)"
      valueReference="92"
      description="Derivative of the articulation angle (= articulation_rate; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="68"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable
      name="der(roll_angle_1)"
      valueReference="93"
      description="Derivative of roll_angle_1 (= roll_rate_1; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="59"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable
      name="der(roll_angle_2)"
      valueReference="94"
      description="Derivative of roll_angle_2 (= roll_rate_2; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="60"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable
      name="der(unsprung_roll_angle_1)"
      valueReference="95"
      description="Derivative of unsprung_roll_angle_1 (= unsprung_roll_rate_1; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="62"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable
      name="der(unsprung_roll_angle_2)"
      valueReference="96"
      description="Derivative of unsprung_roll_angle_2 (= unsprung_roll_rate_2; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="63"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable
      name="der(unsprung_roll_angle_3)"
      valueReference="97"
      description="Derivative of unsprung_roll_angle_3 (= unsprung_roll_rate_3; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="64"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable
      name="der(pendulum_angle_2)"
      valueReference="98"
      description="Derivative of pendulum_angle_2 (= pendulum_rate_2; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="72"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable
      name="der(pendulum_angle_3)"
      valueReference="99"
      description="Derivative of pendulum_angle_3 (= pendulum_rate_3; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="73"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable
      name="der(pendulum_angle_4)"
      valueReference="100"
      description="Derivative of pendulum_angle_4 (= pendulum_rate_4; tractor_semitrailer; single_unit: 0)"
      causality="local"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s" derivative="74"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable
      name="preset"
      valueReference="101"
      description="Parameter preset of the vehicle: paper (the paper&apos;s truck and tractor-semitrailer) or typical (published class data, docs/model.md 8.10). The preset sets the defaults of the vehicle.*, tractor.* and semitrailer.* parameters (their start values are paper&apos;s) and a parameter set explicitly overrides it, whatever order they are set in. The cargo (liquid_density, tank, fills) is not the preset&apos;s"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Preset" start="1"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable
      name="tractor.k_f1"
      valueReference="102"
      description="Suspension roll stiffness of the tractor steer axle (axle 1) k_f1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="240000.0"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable
      name="tractor.k_f2"
      valueReference="103"
      description="Suspension roll stiffness of the tractor drive axle (axle 2) k_f2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="302000.0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable
      name="semitrailer.k_f3"
      valueReference="104"
      description="Suspension roll stiffness of the semitrailer axle group (axle 3) k_f3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="500000.0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable
      name="tractor.k_t1"
      valueReference="105"
      description="Tyre roll stiffness of axle 1 k_t1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="2737000.0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable
      name="tractor.k_t2"
      valueReference="106"
      description="Tyre roll stiffness of axle 2 k_t2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="2660000.0"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable
      name="semitrailer.k_t3"
      valueReference="107"
      description="Tyre roll stiffness of axle 3 k_t3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="1773000.0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable
      name="tractor.k_tr"
      valueReference="108"
      description="Torsional stiffness of the tractor frame k_tr (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable
      name="tractor.k_c"
      valueReference="109"
      description="Roll stiffness of the fifth-wheel coupling k_c (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m/rad" min="0.0" start="5000000.0"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable
      name="tractor.z_u1"
      valueReference="110"
      description="Roll centre above the unsprung CG of axle 1 z_u1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable
      name="tractor.z_u2"
      valueReference="111"
      description="Roll centre above the unsprung CG of axle 2 z_u2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.25"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable
      name="semitrailer.z_u3"
      valueReference="112"
      description="Roll centre above the unsprung CG of axle 3 z_u3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable
      name="tractor.z_r1"
      valueReference="113"
      description="Sprung CG of the tractor&apos;s front share above roll centre 1 z_r1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable
      name="tractor.z_r2"
      valueReference="114"
      description="Sprung CG of the tractor&apos;s rear share above roll centre 2 z_r2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable
      name="semitrailer.z_r3"
      valueReference="115"
      description="Semitrailer tare sprung CG above roll centre 3 z_r3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable
      name="tractor.r_t1"
      valueReference="116"
      description="Tyre (unsprung CG) height of axle 1 R_t1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable
      name="tractor.r_t2"
      valueReference="117"
      description="Tyre (unsprung CG) height of axle 2 R_t2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable
      name="semitrailer.r_t3"
      valueReference="118"
      description="Tyre (unsprung CG) height of axle 3 R_t3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable
      name="tractor.h_5"
      valueReference="119"
      description="Fifth-wheel (kingpin) height above ground h_5 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="1.3"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable
      name="tractor.t_1"
      valueReference="120"
      description="Track width of axle 1 T_1 (&lt;= 4 m) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="2.04"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable
      name="tractor.t_2"
      valueReference="121"
      description="Track width of axle 2 T_2 (&lt;= 4 m) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="1.83"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable
      name="semitrailer.t_3"
      valueReference="122"
      description="Track width of axle 3 T_3 (&lt;= 4 m; the tank&apos;s limits take this track) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="1.83"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable
      name="semitrailer.tank_bottom"
      valueReference="123"
      description="Height of the tank bottom above ground (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="1.2"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable
      name="tractor.m_f"
      valueReference="124"
      description="Tractor sprung mass carried by the front axle W_f / g (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="4300.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable
      name="tractor.m_r"
      valueReference="125"
      description="Tractor sprung mass carried by the rear axle W_r / g (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="1300.0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable
      name="tractor.m_u1"
      valueReference="126"
      description="Unsprung mass of axle 1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="700.0"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable
      name="tractor.m_u2"
      valueReference="127"
      description="Unsprung mass of axle 2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="2000.0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable
      name="semitrailer.m_u3"
      valueReference="128"
      description="Unsprung mass of axle 3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="2100.0"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable
      name="semitrailer.m_t"
      valueReference="129"
      description="Semitrailer tare sprung mass W_t / g (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg" min="0.0" start="6000.0"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable
      name="semitrailer.kappa_t"
      valueReference="130"
      description="Share of the semitrailer tare weight carried by the kingpin kappa_t (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.4"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable
      name="tractor.kappa_fr"
      valueReference="131"
      description="Share of the kingpin load carried by the tractor steer axle kappa_fr (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable
      name="semitrailer.tank_length"
      valueReference="132"
      description="Tank length (the compartments split it in the ratio of their volumes) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="12.0"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable
      name="semitrailer.compartment_volume_1"
      valueReference="133"
      description="Relative volume (= length) of compartment 1 (front) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable
      name="semitrailer.compartment_volume_2"
      valueReference="134"
      description="Relative volume (= length) of compartment 2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable
      name="semitrailer.compartment_volume_3"
      valueReference="135"
      description="Relative volume (= length) of compartment 3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable
      name="semitrailer.compartment_volume_4"
      valueReference="136"
      description="Relative volume (= length) of compartment 4 (rear) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable
      name="semitrailer.compartment_centre_1"
      valueReference="137"
      description="Longitudinal centre of compartment 1 behind the kingpin (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="3.0"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable
      name="semitrailer.compartment_centre_2"
      valueReference="138"
      description="Longitudinal centre of compartment 2 behind the kingpin (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="6.0"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable
      name="semitrailer.compartment_centre_3"
      valueReference="139"
      description="Longitudinal centre of compartment 3 behind the kingpin (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="8.0"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable
      name="semitrailer.compartment_centre_4"
      valueReference="140"
      description="Longitudinal centre of compartment 4 behind the kingpin (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="11.0"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable
      name="semitrailer.axle_group_distance"
      valueReference="141"
      description="Distance of the semitrailer axle group behind the kingpin (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable
      name="tractor.wheelbase"
      valueReference="142"
      description="Tractor wheelbase L_1, steer axle to drive axle (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" start="3.9"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable
      name="tractor.cornering_stiffness_1"
      valueReference="143"
      description="Cornering stiffness of axle group 1 (tractor steer axle) C_1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N/rad" min="0.0" start="408890.0"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable
      name="tractor.cornering_stiffness_2"
      valueReference="144"
      description="Cornering stiffness of axle group 2 (tractor drive axles) C_2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N/rad" min="0.0" start="913610.0"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable
      name="semitrailer.cornering_stiffness_3"
      valueReference="145"
      description="Cornering stiffness of axle group 3 (semitrailer axles) C_3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N/rad" min="0.0" start="659220.0"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable
      name="tractor.yaw_inertia"
      valueReference="146"
      description="Yaw inertia of the whole tractor about its centre of mass (at least its axle point masses&apos; share) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="50149.57986111111"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable
      name="tractor.roll_inertia"
      valueReference="147"
      description="Roll inertia of the tractor&apos;s sprung mass about its centre of mass (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="2869.76430976431"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable
      name="semitrailer.yaw_inertia"
      valueReference="148"
      description="Yaw inertia of the semitrailer tare about its centre of mass (the liquid adds its compartments) (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="72707.28284539076"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable
      name="semitrailer.roll_inertia"
      valueReference="149"
      description="Roll inertia of the semitrailer tare about its centre of mass (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="6699.0"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable
      name="tractor.unsprung_roll_inertia_1"
      valueReference="150"
      description="Roll inertia of axle group 1 about its centre (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="728.28"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable
      name="tractor.unsprung_roll_inertia_2"
      valueReference="151"
      description="Roll inertia of axle group 2 about its centre (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="1674.45"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable
      name="semitrailer.unsprung_roll_inertia_3"
      valueReference="152"
      description="Roll inertia of axle group 3 about its centre (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="kg.m2" min="0.0" start="1758.1725000000001"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable
      name="tractor.suspension_damping_1"
      valueReference="153"
      description="Suspension roll damping of axle group 1 c_f1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="563557.1955719558"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable
      name="tractor.suspension_damping_2"
      valueReference="154"
      description="Suspension roll damping of axle group 2 c_f2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="709142.8044280442"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable
      name="semitrailer.suspension_damping_3"
      valueReference="155"
      description="Suspension roll damping of axle group 3 c_f3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="417450.0"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable
      name="tractor.tyre_damping_1"
      valueReference="156"
      description="Tyre roll damping of axle group 1 c_t1 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable
      name="tractor.tyre_damping_2"
      valueReference="157"
      description="Tyre roll damping of axle group 2 c_t2 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable
      name="semitrailer.tyre_damping_3"
      valueReference="158"
      description="Tyre roll damping of axle group 3 c_t3 (tractor_semitrailer only)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable
      name="contact"
      valueReference="159"
      description="Tyre contact: bilateral (default: section 5&apos;s model, the ground pulls on a lifted tyre) or unilateral (tyres that cannot pull: once a side is unloaded the whole unit pivots about its outer contact, a hybrid with its own lift and landing events, docs/model.md 11.2). Unilateral contact: single_unit in Co-Simulation only (refused with vehicle = tractor_semitrailer and in Model Exchange, whose continuous states and event indicators do not carry the pivot&apos;s degree of freedom and its landing impact)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Contact" start="1"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable
      name="tyres"
      valueReference="160"
      description="Tyre model: linear (default: C alpha per axle) or magic_formula (the 315/80 R22.5 truck tyre&apos;s pure-slip Magic Formula with load sensitivity, per tyre at each side&apos;s load, friction road_friction; docs/model.md 11.1). With magic_formula the vehicle.*_cornering_stiffness (and tractor.*/semitrailer.cornering_stiffness_*) parameters are not used. magic_formula: single_unit in Co-Simulation with either contact, in Model Exchange with contact = bilateral (a continuous model on the six states of section 5); tractor_semitrailer with contact = bilateral in both interfaces, its axle groups with 1, 4 and 4 tyres per side (docs/model.md 11.4)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Tyres" start="1"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable
      name="road_friction"
      valueReference="161"
      description="Road friction lambda_mu of the magic_formula tyres, in (0, 2] (1: the tyre data&apos;s dry road; about 0.3-0.5 wet or icy); not used with linear tyres"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable
      name="tyres_per_side.front"
      valueReference="162"
      description="Tyres per side of the front axle, 1 (singles) to 4 (magic_formula tyres: the axle&apos;s load shared among them)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Integer min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable
      name="tyres_per_side.rear"
      valueReference="163"
      description="Tyres per side of the rear axle, 1 to 4 (default 2: duals; magic_formula tyres: the axle&apos;s load shared among them)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Integer min="1" max="4" start="2"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable
      name="lift_height_1"
      valueReference="164"
      description="height of axle 1&apos;s lifted tyres above the road (0 in contact) (single_unit with contact = unilateral or tyres = magic_formula, docs/model.md 11; otherwise 0: section 5&apos;s model and the tractor_semitrailer have no lift; Model Exchange takes bilateral contact only, which never lifts)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable
      name="lift_height_2"
      valueReference="165"
      description="height of axle 2&apos;s lifted tyres above the road (0 in contact) (single_unit with contact = unilateral or tyres = magic_formula, docs/model.md 11; otherwise 0: section 5&apos;s model and the tractor_semitrailer have no lift; Model Exchange takes bilateral contact only, which never lifts)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable
      name="lift_height_3"
      valueReference="166"
      description="height of axle 3&apos;s lifted tyres above the road (0 in contact; the single unit has two axles: 0; the tractor_semitrailer&apos;s lift is not built: 0)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable
      name="rolled_over"
      valueReference="167"
      description="1 once the unit&apos;s centre of gravity has passed its outer contact line (single_unit with contact = unilateral or tyres = magic_formula, docs/model.md 11; otherwise 0: section 5&apos;s model and the tractor_semitrailer have no lift; Model Exchange takes bilateral contact only, which never lifts)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable
      name="sliding"
      valueReference="168"
      description="1 while an axle is at its friction limit (Magic Formula tyres) (tyres = magic_formula, docs/model.md 11.1 and 11.4: the single unit&apos;s axles, or the tractor_semitrailer&apos;s axle groups; false with linear tyres)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="4"/>
      <Unknown index="5" dependencies="5"/>
      <Unknown index="6" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="7" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="8" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="9" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="10" dependencies="10"/>
      <Unknown index="11" dependencies="11"/>
      <Unknown index="12" dependencies="12"/>
      <Unknown index="13" dependencies="13"/>
      <Unknown index="14" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 62 63 64"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies="3 55"/>
      <Unknown index="46"/>
      <Unknown index="59" dependencies="59"/>
      <Unknown index="60" dependencies="60"/>
      <Unknown index="61" dependencies="4"/>
      <Unknown index="62" dependencies="62"/>
      <Unknown index="63" dependencies="63"/>
      <Unknown index="64" dependencies="64"/>
      <Unknown index="65" dependencies="3 55 56 57 58 62"/>
      <Unknown index="66" dependencies="3 55 56 57 58 63"/>
      <Unknown index="67" dependencies="3 55 56 57 58 64"/>
      <Unknown index="68" dependencies="68"/>
      <Unknown index="69" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="70" dependencies="10 75"/>
      <Unknown index="71" dependencies="5"/>
      <Unknown index="72" dependencies="72"/>
      <Unknown index="73" dependencies="73"/>
      <Unknown index="74" dependencies="74"/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169"/>
    </Outputs>
    <Derivatives>
      <Unknown index="47" dependencies="2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="48" dependencies="2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="49" dependencies="12"/>
      <Unknown index="50" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="51" dependencies="13"/>
      <Unknown index="52" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="84" dependencies="2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="85" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="86" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="87" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="88" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="89" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="90" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="91" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="92" dependencies="1 2 3 4 5 10 11 12 13 55 56 57 58 59 60 62 63 64 68 72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="93" dependencies="75"/>
      <Unknown index="94" dependencies="76"/>
      <Unknown index="95" dependencies="77"/>
      <Unknown index="96" dependencies="78"/>
      <Unknown index="97" dependencies="79"/>
      <Unknown index="98" dependencies="80"/>
      <Unknown index="99" dependencies="81"/>
      <Unknown index="100" dependencies="82"/>
      <Unknown index="101" dependencies="83"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="7" dependencies="3 55 56 57 58"/>
      <Unknown index="8" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="9" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="1 2 3"/>
      <Unknown index="15" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="16" dependencies="3 55"/>
      <Unknown index="46" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="47" dependencies="2 3 55 56 57 58"/>
      <Unknown index="48" dependencies="2 3 55 56 57 58"/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies="2 3 55 56 57 58"/>
      <Unknown index="85" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="86" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="87" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="88" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="89" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="90" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="91" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="92" dependencies="1 2 3 55 56 57 58"/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies="1 2 3 55 56 57 58"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
