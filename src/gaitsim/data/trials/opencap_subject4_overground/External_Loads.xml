<?xml version="1.0" encoding="UTF-8" ?>
<!-- Written for gaitsim (not part of the source repository): which columns of
     walking4_grf.mot push which foot.  The repository's own external-loads file applies both
     to talus_r, a placeholder; ground_force_1 is the right foot and ground_force_2 the left,
     by where their centres of pressure lie. -->
<OpenSimDocument Version="40000">
	<ExternalLoads name="walking4">
		<objects>
			<ExternalForce name="GRF_r">
				<applied_to_body>calcn_r</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>ground_force_1_v</force_identifier>
				<point_identifier>ground_force_1_p</point_identifier>
				<torque_identifier>ground_force_1_m</torque_identifier>
			</ExternalForce>
			<ExternalForce name="GRF_l">
				<applied_to_body>calcn_l</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>ground_force_2_v</force_identifier>
				<point_identifier>ground_force_2_p</point_identifier>
				<torque_identifier>ground_force_2_m</torque_identifier>
			</ExternalForce>
		</objects>
		<groups />
		<datafile>walking4_grf.mot</datafile>
	</ExternalLoads>
</OpenSimDocument>
