<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<ExternalLoads name="default_swing_grf">
		<objects>
			<ExternalForce name="stance_foot">
				<applied_to_body>calcn_l</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>l_ground_force_v</force_identifier>
				<point_identifier>l_ground_force_p</point_identifier>
				<torque_identifier>l_ground_torque_</torque_identifier>
			</ExternalForce>
			<ExternalForce name="swing_foot">
				<applied_to_body>calcn_r</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>r_ground_force_v</force_identifier>
				<point_identifier>r_ground_force_p</point_identifier>
				<torque_identifier>r_ground_torque_</torque_identifier>
			</ExternalForce>
		</objects>
		<groups />
		<datafile>swing_grf.mot</datafile>
	</ExternalLoads>
</OpenSimDocument>
