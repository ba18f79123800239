<?xml version="1.0" encoding="UTF-8"?>
<!-- KME robot description (kmeFormat 1; docs/formats.md, docs/hardware.md). Ids and joint pattern as the OP3's (robot-facts). Left/right servos are mounted mirrored: a pair mirrors with sign -1 (value 1023 - v about the centre). AX-12A: 59 rpm, 1.5 N m at 12 V. -->
<Robot kmeFormat="1">
	<name>bioloid-a</name>
	<manufacturer>ROBOTIS</manufacturer>
	<type>Bioloid Premium type A</type>
	<description>Bioloid Premium humanoid, type A: 18 x AX-12A, Dynamixel Protocol 1.0; values in servo id order (1 r_sho_pitch .. 18 l_ank_roll)</description>
	<limits>the AX-12A's own range (0..1023 over 300 degrees); the frame stops some joints earlier: tighten these for your robot</limits>
	<JointNumber>18</JointNumber>

	<Chain name="LArm" color="#3F6FD8" side="left" row="1"/>
	<Chain name="RArm" color="#D8553F" side="right" row="1"/>
	<Chain name="LLeg" color="#2F9FC0" side="left" row="2"/>
	<Chain name="RLeg" color="#D8902F" side="right" row="2"/>

	<Joint>
		<name>l_sho_pitch</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>r_sho_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>1</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>r_sho_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_sho_roll</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>r_sho_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>3</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>r_sho_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_el</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>r_el</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>5</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>r_el</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_sho_pitch</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>l_sho_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>0</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>l_sho_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_sho_roll</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>l_sho_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>2</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>l_sho_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_el</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>l_el</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>4</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>l_el</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_hip_yaw</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_hip_yaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>7</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_hip_yaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_hip_roll</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_hip_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>9</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_hip_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_hip_pitch</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_hip_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>11</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_hip_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_knee</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_knee</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>13</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_knee</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_ank_pitch</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_ank_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>15</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_ank_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>l_ank_roll</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_ank_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>17</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_ank_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_hip_yaw</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_hip_yaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>6</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_hip_yaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_hip_roll</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_hip_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>8</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_hip_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_hip_pitch</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_hip_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>10</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_hip_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_knee</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_knee</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>12</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_knee</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_ank_pitch</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_ank_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>14</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_ank_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<Joint>
		<name>r_ank_roll</name>
		<minBound>-2.61799</minBound>
		<maxBound>2.61799</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_ank_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>16</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_ank_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>6.178</maxVelocity>
		<maxEffort>1.5</maxEffort>
		<stallTorque>1.5</stallTorque>
	</Joint>

	<!-- 18 x AX-12A on one Protocol 1.0 bus at 1 Mbaud; ids 1..18 as the type A manual numbers them;
	     joint angle 0 is servo position 512, angles in the servos' own direction -->
	<hardware backend="dynamixel" device="/dev/ttyUSB0" baud="1000000" protocol="1.0" model="AX-12A">
		<param name="return_delay_us">0</param>
		<joint name="r_sho_pitch" id="1"/>
		<joint name="l_sho_pitch" id="2"/>
		<joint name="r_sho_roll" id="3"/>
		<joint name="l_sho_roll" id="4"/>
		<joint name="r_el" id="5"/>
		<joint name="l_el" id="6"/>
		<joint name="r_hip_yaw" id="7"/>
		<joint name="l_hip_yaw" id="8"/>
		<joint name="r_hip_roll" id="9"/>
		<joint name="l_hip_roll" id="10"/>
		<joint name="r_hip_pitch" id="11"/>
		<joint name="l_hip_pitch" id="12"/>
		<joint name="r_knee" id="13"/>
		<joint name="l_knee" id="14"/>
		<joint name="r_ank_pitch" id="15"/>
		<joint name="l_ank_pitch" id="16"/>
		<joint name="r_ank_roll" id="17"/>
		<joint name="l_ank_roll" id="18"/>
	</hardware>
</Robot>
