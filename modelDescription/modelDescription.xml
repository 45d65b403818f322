<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ASST" guid="{f8455930-608c-1f85-6a2f-280df995f384}" description="Anti Stick-Slip Tool after &apos;Internal Mechanics of Anti Stick-Slip Tool&apos;: a helical spline with a pre-loaded spring between the top section and the BHA below, exact event-located solution of Eqs (1)-(16). Give the top&apos;s motion and the rock&apos;s loads: the default experiment holds the top at rest under the mean loads of Section 4.1, where T_e &gt; T_a, so the tool activates at t = 0 and the bit turns backwards (documentation/index.html)" author="ASST FMU project" version="0.1.0" generationTool="asst 0.1.0 build.rs" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ASST" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/rad">
      <BaseUnit m="1" rad="-1"/>
    </Unit>
    <Unit name="kg.m">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/rad">
      <BaseUnit kg="1" m="1" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.s/rad">
      <BaseUnit kg="1" m="1" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.s">
      <BaseUnit kg="1" m="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle" description="Rotation angle">
      <Real quantity="Angle" unit="rad"/>
    </SimpleType>
    <SimpleType name="Length" description="Length or axial displacement">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Force" description="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="Torque" description="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Mass" description="Mass">
      <Real quantity="Mass" unit="kg"/>
    </SimpleType>
    <SimpleType name="Inertia" description="Moment of inertia about the tool axis">
      <Real quantity="MomentOfInertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant" description="Axial spring stiffness">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
    </SimpleType>
    <SimpleType name="TranslationalDampingConstant" description="Axial damping coefficient">
      <Real quantity="TranslationalDampingConstant" unit="N.s/m"/>
    </SimpleType>
    <SimpleType name="Acceleration" description="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="AngularVelocity" description="Angular velocity">
      <Real quantity="AngularVelocity" unit="rad/s"/>
    </SimpleType>
    <SimpleType name="Velocity" description="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="LeadPerAngle" description="Axial travel per radian of relative rotation">
      <Real unit="m/rad"/>
    </SimpleType>
    <SimpleType name="Coefficient" description="Dimensionless coefficient">
      <Real/>
    </SimpleType>
    <SimpleType name="InertiaCoupling" description="Load per unit acceleration between the angular and the axial motion">
      <Real unit="kg.m"/>
    </SimpleType>
    <SimpleType name="Energy" description="Work or energy">
      <Real quantity="Energy" unit="J"/>
    </SimpleType>
    <SimpleType name="ForcePerAngle" description="Axial force per radian of rotation">
      <Real unit="N/rad"/>
    </SimpleType>
    <SimpleType name="ForcePerAngularVelocity" description="Axial force per unit angular velocity">
      <Real unit="N.s/rad"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant" description="Torque per radian of rotation">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant" description="Torque per unit angular velocity">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="TorquePerVelocity" description="Torque per unit axial velocity">
      <Real unit="N.s"/>
    </SimpleType>
    <SimpleType name="TorquePerLength" description="Torque per metre of axial displacement">
      <Real unit="N"/>
    </SimpleType>
    <SimpleType name="ToolStateCode" description="State of Table 1: 0 non-activated, 1 compression, 2 transient equilibrium, 3 expansion">
      <Integer min="0" max="3"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events (switches of the model&apos;s state) with their exact time and kind"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: illegal call sequences, bad arguments, failed steps"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (internal faults)"/>
    <Category name="logAll" description="Everything above, and a trace of every FMI call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="Phi_t" valueReference="0" description="Rotation of the top section Phi_t, positive in the sense of drilling rotation" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="U_t" valueReference="1" description="Axial displacement of the top section U_t, positive downwards" causality="input" variability="continuous">
      <Real declaredType="Length" unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="W_b" valueReference="2" description="Weight on bit W_b: axial load of the rock on the bit, positive when it pushes the bit upwards (start: 8e4 N, the mean load of Section 4.1)" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="80000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="T_b" valueReference="3" description="Torque on bit T_b: the rock&apos;s resisting torque, positive against the rotation (start: 8e3 N.m, the mean load of Section 4.1)" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="8000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="Phi_b" valueReference="10" description="Rotation of the lower part (BHA below the tool) Phi_b = Phi_t - dPhi" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="U_b" valueReference="11" description="Axial displacement of the lower part U_b = U_t - dU, positive downwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="omega_b" valueReference="12" description="Angular velocity of the lower part, dPhi_b/dt" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="v_b" valueReference="13" description="Axial velocity of the lower part dU_b/dt, positive downwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="dPhi" valueReference="14" description="Relative rotation dPhi = Phi_t - Phi_b &gt;= 0: the lag of the bit behind the top (Eq 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="dU" valueReference="15" description="Axial contraction of the tool dU = U_t - U_b = alpha dPhi &gt;= 0 (Eq 1): the bit retracts by dU" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="T_e" valueReference="16" description="External torque compressing the tool, T_e = r_i M_b U_t&apos;&apos; + I_b Phi_t&apos;&apos; + r_i W_b + T_b (Eq 11), with the radius of the law in force (r_c at rest and compressing, r_e expanding, with friction_model = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="T_i" valueReference="17" description="Internal torque that expands the tool, T_i = T_a + D_b alpha r_i dPhi&apos; + K_b alpha r_i dPhi (Eq 12), with the radius of the law in force (r_c or r_e with friction_model = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="T_top" valueReference="18" description="Torque the top section passes to the lower part, I_b Phi_b&apos;&apos; + T_b (Eq 7), positive in the sense of rotation; the lower part acts on the top with its opposite" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="F_top" valueReference="19" description="Axial force the top section passes to the lower part, M_b U_b&apos;&apos; - M_b g + W_b (Eq 6), positive downwards; the lower part acts on the top with its opposite" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="T_top_mean" valueReference="20" description="T_top averaged over the last communication step, the impulses of the stops included: h T_top_mean is the angular momentum the tool passed up over the step, I_b (omega_b(t + h) - omega_b(t)) + int T_b (Eq 7 integrated); before the first step the value at the start. Constant between communication points: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="F_top_mean" valueReference="21" description="F_top averaged over the last communication step, the impulses of the stops included: M_b (v_b(t + h) - v_b(t)) / h - M_b g + mean W_b (Eq 6 integrated); before the first step the value at the start. Constant between communication points: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="T_top0" valueReference="22" description="The part of T_top that does not depend on the top&apos;s accelerations: T_top = T_top0 + J_tt Phi_t&apos;&apos; + J_tu U_t&apos;&apos; in the state holding" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="F_top0" valueReference="23" description="The part of F_top that does not depend on the top&apos;s accelerations: F_top = F_top0 + J_ut Phi_t&apos;&apos; + J_uu U_t&apos;&apos; in the state holding" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="J_tt" valueReference="24" description="Interface inertia dT_top/dPhi_t&apos;&apos;: I_b at rest, I_b M_b alpha r_i / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Inertia" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="J_tu" valueReference="25" description="Interface inertia dT_top/dU_t&apos;&apos;: 0 at rest, -I_b r_i M_b / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="InertiaCoupling" unit="kg.m"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="J_ut" valueReference="26" description="Interface inertia dF_top/dPhi_t&apos;&apos;: 0 at rest, -M_b alpha I_b / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="InertiaCoupling" unit="kg.m"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="J_uu" valueReference="27" description="Interface inertia dF_top/dU_t&apos;&apos;: M_b at rest, M_b I_b / M_eq activated; constant in the state holding (it changes only at an event): its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Mass" unit="kg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="W_top" valueReference="28" description="Work of the top section on the tool since the start, int (T_top Phi_t&apos; + F_top U_t&apos;) dt (0 unless energy = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="W_bit" valueReference="29" description="Work of the rock&apos;s loads on the bit since the start, -int (T_b Phi_b&apos; + W_b U_b&apos;) dt, negative while drilling (0 unless energy = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="W_g" valueReference="30" description="Work of gravity on the lower part since the start, M_b g (U_b - U_b(start)) (0 unless energy = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="dE_stored" valueReference="31" description="Change since the start of the stored energy, the lower part&apos;s kinetic energy plus the spring&apos;s P dU + K_b dU^2 / 2; W_top + W_bit + W_g = dE_stored + D_friction + D_damper + D_impact (0 unless energy = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="D_friction" valueReference="32" description="Energy dissipated by the spline&apos;s friction since the start, int (T_top - alpha L) dPhi&apos; dt; &gt;= 0 at every instant with friction_model = 1, negative in compression with the paper&apos;s model (0 unless energy = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="D_damper" valueReference="33" description="Energy dissipated by the axial damper D_b since the start (0 unless energy = 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="D_impact" valueReference="34" description="Energy taken by the impacts at the return stop and the end stop since the start (0 unless energy = 1); it changes only at an impact: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="T_stops_mean" valueReference="35" description="The stops&apos; share of T_top_mean: the angular momentum the lower part took at the impacts of the last step, over h (0 without one). Against a top of inertia I_t the top took the opposite at once: a master gives it to the body of inertia I_t alone (DrillString&apos;s T_stops_mean), the rest of T_top_mean as before. Constant between communication points: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="F_stops_mean" valueReference="36" description="The stops&apos; share of F_top_mean: the axial momentum the lower part took at the impacts of the last step, over h (0 without one); against a top of mass M_t, for the body of mass M_t alone (DrillString&apos;s F_stops_mean). Constant between communication points: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="C_tt" valueReference="37" description="Interface damping dT_top/dPhi_t&apos;: dT_b/domega_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="C_tu" valueReference="38" description="Interface damping dT_top/dU_t&apos;: dT_b/dv_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="TorquePerVelocity" unit="N.s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="C_ut" valueReference="39" description="Interface damping dF_top/dPhi_t&apos;: dW_b/domega_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="ForcePerAngularVelocity" unit="N.s/rad"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="C_uu" valueReference="40" description="Interface damping dF_top/dU_t&apos;: dW_b/dv_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="K_tt" valueReference="41" description="Interface stiffness dT_top/dPhi_t: dT_b/dPhi_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="K_tu" valueReference="42" description="Interface stiffness dT_top/dU_t: dT_b/dU_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="TorquePerLength" unit="N"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="K_ut" valueReference="43" description="Interface stiffness dF_top/dPhi_t: dW_b/dPhi_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="ForcePerAngle" unit="N/rad"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="K_uu" valueReference="44" description="Interface stiffness dF_top/dU_t: dW_b/dU_b over the step from the communication point, from the rock&apos;s slopes while the lower part moves with the top (at rest, or held), 0 while it slides (the tool integrates the slopes with the relative motion): a master may take it on the body that drives the top over the step, implicitly (DrillString&apos;s input of the same name), and T_slopes_mean, F_slopes_mean then say what of it the tool passed up. Constant in the state holding: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="TranslationalSpringConstant" unit="N/m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="T_slopes_mean" valueReference="45" description="The share of T_top_mean that the interface damping and stiffness of the last step&apos;s start carry along the tool&apos;s own top over the step: the mean of C_tt dPhi_t&apos; + C_tu dU_t&apos; + K_tt dPhi_t + K_tu dU_t, each the change since the step&apos;s start (0 when the step started sliding). A master that takes C and K on its body over the step (DrillString&apos;s input of the same name) has given that much already. Constant between communication points: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="F_slopes_mean" valueReference="46" description="The share of F_top_mean that the interface damping and stiffness of the last step&apos;s start carry along the tool&apos;s own top over the step: the mean of C_ut dPhi_t&apos; + C_uu dU_t&apos; + K_ut dPhi_t + K_uu dU_t (DrillString&apos;s input of the same name). Constant between communication points: its derivative is 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="Phi_top" valueReference="47" description="The top section&apos;s angle as the tool has it now, the one its loads are of: Phi_t as set, or after a step the tool&apos;s own (DrillString&apos;s Phi_tool: the interface stiffness carries the loads to the string&apos;s own)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="omega_top" valueReference="48" description="The top section&apos;s angular velocity as the tool has it now, the one its loads are of: its own, continuous (DrillString&apos;s omega_tool: the interface damping carries the loads to the string&apos;s own)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="U_top" valueReference="49" description="The top section&apos;s axial position as the tool has it now (DrillString&apos;s U_tool)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="v_top" valueReference="50" description="The top section&apos;s axial velocity as the tool has it now, its own (DrillString&apos;s v_tool)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="M_b" valueReference="100" description="Mass of the BHA below the tool M_b (Table 2), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" unit="kg" min="0.0" start="11100.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="I_b" valueReference="101" description="Inertia of the BHA below the tool I_b (Table 2), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" min="0.0" start="60.8"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="K_b" valueReference="102" description="Axial spring stiffness K_b (Table 2), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" min="0.0" start="950000.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="D_b" valueReference="103" description="Axial damping D_b (Table 2), &gt;= 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="theta" valueReference="104" description="Lead angle of the helical spline theta (Table 2); atan(mu) &lt; theta &lt; pi/2 so that r_i &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" min="0.0" max="1.5707963267948966" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="P" valueReference="105" description="Static pre-load of the spring P (Eq 2, Table 2), &gt;= 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Force" unit="N" min="0.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="r_s" valueReference="106" description="Mean radius of the spline thread r_s (Table 2), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" min="0.0" start="0.081"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="mu" valueReference="107" description="Friction coefficient of the thread mu (Table 2), &gt;= 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Coefficient" min="0.0" start="0.19"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="g" valueReference="108" description="Gravitational acceleration g, &gt;= 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Acceleration" unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="friction_model" valueReference="109" description="Spline friction: 0 = the paper&apos;s (r_i = r_s tan(theta - atan(mu)) in compression and expansion, Eq 8), 1 = power screw (r_c = r_s tan(theta + atan(mu)) while the torque drives the spline, r_e = r_s tan(theta - atan(mu)) while the spring drives it back, and sticking in between; docs/physics.md)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="stroke" valueReference="110" description="Stroke of the tool: the largest contraction dU before the spline meets its end stop [m]; 0 = unlimited (the paper)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="e_stroke" valueReference="111" description="Coefficient of restitution at the end stop dU = stroke: 0 = plastic (the tool rides the stop), 1 = elastic" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Coefficient" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="e_return" valueReference="112" description="Coefficient of restitution at the return stop dU = 0: 0 = plastic (the paper), 1 = elastic" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Coefficient" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="energy" valueReference="113" description="Energy accounting: 1 = integrate the work of the top and the bit and the energy dissipated by the spline, the damper and the stops over the run (docs/physics.md); 0 = off (no cost)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="omega_t_start" valueReference="114" description="Angular velocity of the top (and of the tool at rest with it) at the start when the master gives no input derivative (0: the top starts from rest)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="v_t_start" valueReference="115" description="Axial velocity of the top (and of the tool at rest with it) at the start when the master gives no input derivative, positive downwards" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="I_t" valueReference="116" description="Inertia of the body that drives the top section (a drill string&apos;s lowest element), against which the stops resolve their impacts: the top&apos;s speed jumps with the lower part&apos;s [kg m2]; 0 = a top of infinite inertia, whose motion the inputs impose (the paper)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="M_t" valueReference="117" description="Mass of the body that drives the top section, against which the stops resolve their impacts axially [kg]; 0 = a top of infinite mass (the paper)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" unit="kg" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="alpha" valueReference="200" description="Constraint constant alpha = r_s tan(theta): dU = alpha dPhi (Eq 1)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="LeadPerAngle" unit="m/rad"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="r_i" valueReference="201" description="Effective radius of the internal constraint r_i = r_s tan(theta - atan(mu)) (Eq 8)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="M_eq" valueReference="202" description="Equivalent inertia M_eq = M_b alpha r_i + I_b (Eq 9)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Inertia" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="T_a" valueReference="203" description="Activation torque T_a = r_i (P + M_b g) (Eq 13)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="r_c" valueReference="204" description="Effective radius of the spline while the torque drives it: r_s tan(theta + atan(mu)) with friction_model = 1, r_i with the paper&apos;s model; from rest the tool activates above r_c (P + M_b g - W_b - M_b U_t&apos;&apos;)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="r_e" valueReference="205" description="Effective radius of the spline while the spring drives it back: r_s tan(theta - atan(mu)), the paper&apos;s r_i, in both models" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="state" valueReference="300" description="State of Table 1 holding just after the current time: 0 non-activated, 1 compression, 2 transient equilibrium (lasting), 3 expansion" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="ToolStateCode" min="0" max="3"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="n_activations" valueReference="301" description="Number of activations since the start, re-activations at a return included" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="n_turns" valueReference="302" description="Number of turns (dPhi&apos; = 0 with dPhi &gt; 0) since the start" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="n_returns" valueReference="303" description="Number of returns (plastic stops at dPhi = 0) since the start" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="n_sticks" valueReference="304" description="Number of sticks (dPhi&apos; = 0 held for a positive time with friction_model = 1) since the start" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="n_stroke_ends" valueReference="305" description="Number of impacts at the end stop dU = stroke since the start (a sequence of bounces ending at rest on it counts its end too)" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="n_bounces" valueReference="306" description="Number of bounces off the return stop (e_return &gt; 0) since the start" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="n_flanks" valueReference="307" description="Number of changes of the loaded flank of the spline (the axial load on it changed sign while sliding, friction_model = 1) since the start" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="dW_b_dPhi" valueReference="400" description="dW_b/dPhi_b, the weight on bit&apos;s slope with the lower part&apos;s angle, at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="ForcePerAngle" unit="N/rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="dW_b_domega" valueReference="401" description="dW_b/domega_b, with its angular velocity, at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="ForcePerAngularVelocity" unit="N.s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="dW_b_dU" valueReference="402" description="dW_b/dU_b, with its axial position (the rock&apos;s axial stiffness), at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="dW_b_dv" valueReference="403" description="dW_b/dv_b, with its axial velocity (the rock&apos;s axial damping), at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="dT_b_dPhi" valueReference="404" description="dT_b/dPhi_b, the torque on bit&apos;s slope with the lower part&apos;s angle, at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="dT_b_domega" valueReference="405" description="dT_b/domega_b, with its angular velocity (the friction&apos;s damping; negative where it weakens with speed), at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="dT_b_dU" valueReference="406" description="dT_b/dU_b, with its axial position, at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="TorquePerLength" unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="dT_b_dv" valueReference="407" description="dT_b/dv_b, with its axial velocity, at the communication point (BitRock&apos;s output of the same name): over the next step the tool takes W_b and T_b as their values plus the slopes times the change of the lower part&apos;s motion, integrated with the relative motion (docs/coupling.md, &quot;The rock&apos;s slopes&quot;). Held over the step: an input derivative is ignored. 0 (the default): the load as set, held or with its derivatives" causality="input" variability="continuous">
      <Real declaredType="TorquePerVelocity" unit="N.s" start="0.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="Phi_b_rock" valueReference="408" description="The lower part&apos;s angle Phi_b (BitRock&apos;s Phi_eval) at which the rock evaluated W_b, T_b and their slopes: once the master sets it, the linear law is about this motion rather than the lower part&apos;s at the communication point (a master that passes the bit&apos;s motion a step late, Jacobi, gives the loads of the motion before). Held over the step: an input derivative is ignored" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="omega_b_rock" valueReference="409" description="The lower part&apos;s angular velocity omega_b (BitRock&apos;s omega_eval) at which the rock evaluated W_b, T_b and their slopes: once the master sets it, the linear law is about this motion rather than the lower part&apos;s at the communication point (a master that passes the bit&apos;s motion a step late, Jacobi, gives the loads of the motion before). Held over the step: an input derivative is ignored" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="U_b_rock" valueReference="410" description="The lower part&apos;s axial position U_b (BitRock&apos;s U_eval) at which the rock evaluated W_b, T_b and their slopes: once the master sets it, the linear law is about this motion rather than the lower part&apos;s at the communication point (a master that passes the bit&apos;s motion a step late, Jacobi, gives the loads of the motion before). Held over the step: an input derivative is ignored" causality="input" variability="continuous">
      <Real declaredType="Length" unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="v_b_rock" valueReference="411" description="The lower part&apos;s axial velocity v_b (BitRock&apos;s v_eval) at which the rock evaluated W_b, T_b and their slopes: once the master sets it, the linear law is about this motion rather than the lower part&apos;s at the communication point (a master that passes the bit&apos;s motion a step late, Jacobi, gives the loads of the motion before). Held over the step: an input derivative is ignored" causality="input" variability="continuous">
      <Real declaredType="Velocity" unit="m/s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies="2"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="1 2 3 4"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="1 2 3 4"/>
      <Unknown index="14" dependencies="1 2 3 4"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies="1 2 3 4"/>
      <Unknown index="18" dependencies="1 2 3 4"/>
      <Unknown index="19" dependencies="1 2 3 4"/>
      <Unknown index="20" dependencies="1 2 3 4"/>
      <Unknown index="21" dependencies="1 2 3 4"/>
      <Unknown index="22" dependencies="1 2 3 4"/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies="1 2 3 4 83"/>
      <Unknown index="33" dependencies="1 2 3 4 85"/>
      <Unknown index="34" dependencies="1 2 3 4 79"/>
      <Unknown index="35" dependencies="1 2 3 4 81"/>
      <Unknown index="36" dependencies="1 2 3 4 82"/>
      <Unknown index="37" dependencies="1 2 3 4 84"/>
      <Unknown index="38" dependencies="1 2 3 4 78"/>
      <Unknown index="39" dependencies="1 2 3 4 80"/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="1"/>
      <Unknown index="43" dependencies="1"/>
      <Unknown index="44" dependencies="2"/>
      <Unknown index="45" dependencies="2"/>
      <Unknown index="70" dependencies="1 2 3 4"/>
      <Unknown index="71" dependencies="1 2 3 4"/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies="2"/>
      <Unknown index="7" dependencies="60"/>
      <Unknown index="8" dependencies="61"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="3 4 46 47 50 52 53 55"/>
      <Unknown index="12" dependencies="46 50 51 52 53 54 55"/>
      <Unknown index="13" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="14" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="15" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="16" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="17" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="18" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="19" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="20" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="21" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="22" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies="3 4 46 47 50 51 52 53 54 55 83"/>
      <Unknown index="33" dependencies="3 4 46 47 50 51 52 53 54 55 85"/>
      <Unknown index="34" dependencies="3 4 46 47 50 51 52 53 54 55 79"/>
      <Unknown index="35" dependencies="3 4 46 47 50 51 52 53 54 55 81"/>
      <Unknown index="36" dependencies="3 4 46 47 50 51 52 53 54 55 82"/>
      <Unknown index="37" dependencies="3 4 46 47 50 51 52 53 54 55 84"/>
      <Unknown index="38" dependencies="3 4 46 47 50 51 52 53 54 55 78"/>
      <Unknown index="39" dependencies="3 4 46 47 50 51 52 53 54 55 80"/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="1"/>
      <Unknown index="43" dependencies="60"/>
      <Unknown index="44" dependencies="2"/>
      <Unknown index="45" dependencies="61"/>
      <Unknown index="64" dependencies="50 52"/>
      <Unknown index="65" dependencies="50 52 53"/>
      <Unknown index="66" dependencies="46 47 50 52 53"/>
      <Unknown index="67" dependencies="46 50 51 52 53 54"/>
      <Unknown index="68" dependencies="50 52 53 55"/>
      <Unknown index="69" dependencies="50 52 53"/>
      <Unknown index="70" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="71" dependencies="3 4 46 47 50 51 52 53 54 55"/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
