<?xml version="1.0" encoding="UTF-8"?>
<!-- KME robot description (kmeFormat 1; docs/formats.md, docs/hardware.md). Joint names, ids and limits
     from TheRobotStudio SO-ARM100 (Simulation/SO101/so101_new_calib.urdf) and lerobot; the mirror map
     reflects the arm in its own vertical plane (pan and wrist roll change sign). STS3215 at 7.4 V:
     about 45 rpm (unverified), 1.9 N m. -->
<Robot kmeFormat="1">
	<name>so101</name>
	<manufacturer>TheRobotStudio / Hugging Face</manufacturer>
	<type>SO-101</type>
	<description>SO-101 arm: 6 x Feetech STS3215 (ids 1..6), 1 Mbaud; values in id order</description>
	<limits>the URDF's joint limits (so101_new_calib.urdf), about the middle of each joint's range</limits>
	<JointNumber>6</JointNumber>

	<Chain name="Arm" color="#3F8FD8" side="centre" row="1"/>
	<Chain name="Gripper" color="#C8A040" side="centre" row="2"/>

	<Joint>
		<name>shoulder_pan</name>
		<minBound>-1.91986</minBound>
		<maxBound>1.91986</maxBound>
		<step>0.0</step>
		<color>#3F8FD8</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>0</indexOrder>
		<chain>Arm</chain>
		<mirrorPartner>shoulder_pan</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.7</maxVelocity>
		<maxEffort>1.9</maxEffort>
	</Joint>

	<Joint>
		<name>shoulder_lift</name>
		<minBound>-1.74533</minBound>
		<maxBound>1.74533</maxBound>
		<step>0.0</step>
		<color>#3F8FD8</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>1</indexOrder>
		<chain>Arm</chain>
		<mirrorPartner>shoulder_lift</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.7</maxVelocity>
		<maxEffort>1.9</maxEffort>
	</Joint>

	<Joint>
		<name>elbow_flex</name>
		<minBound>-1.69</minBound>
		<maxBound>1.69</maxBound>
		<step>0.0</step>
		<color>#3F8FD8</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>2</indexOrder>
		<chain>Arm</chain>
		<mirrorPartner>elbow_flex</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.7</maxVelocity>
		<maxEffort>1.9</maxEffort>
	</Joint>

	<Joint>
		<name>wrist_flex</name>
		<minBound>-1.65806</minBound>
		<maxBound>1.65806</maxBound>
		<step>0.0</step>
		<color>#3F8FD8</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>3</indexOrder>
		<chain>Arm</chain>
		<mirrorPartner>wrist_flex</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.7</maxVelocity>
		<maxEffort>1.9</maxEffort>
	</Joint>

	<Joint>
		<name>wrist_roll</name>
		<minBound>-2.74385</minBound>
		<maxBound>2.84121</maxBound>
		<step>0.0</step>
		<color>#3F8FD8</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>4</indexOrder>
		<chain>Arm</chain>
		<mirrorPartner>wrist_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.7</maxVelocity>
		<maxEffort>1.9</maxEffort>
	</Joint>

	<Joint>
		<name>gripper</name>
		<minBound>-0.174533</minBound>
		<maxBound>1.74533</maxBound>
		<step>0.0</step>
		<color>#C8A040</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>5</indexOrder>
		<chain>Gripper</chain>
		<mirrorPartner>gripper</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.7</maxVelocity>
		<maxEffort>1.9</maxEffort>
	</Joint>

	<!-- 6 x STS3215 on one Feetech bus at 1 Mbaud. Joint angle 0 is servo position 2048; after calibrating
	     an arm (the middle of each joint's travel), put the difference in offset="..." -->
	<hardware backend="feetech" device="/dev/ttyACM0" baud="1000000" protocol="sts" model="STS3215">
		<joint name="shoulder_pan" id="1"/>
		<joint name="shoulder_lift" id="2"/>
		<joint name="elbow_flex" id="3"/>
		<joint name="wrist_flex" id="4"/>
		<joint name="wrist_roll" id="5"/>
		<joint name="gripper" id="6"/>
	</hardware>
</Robot>
