<?xml version="1.0" encoding="UTF-8"?>
<!-- KME robot description (kmeFormat 1; docs/formats.md, docs/hardware.md). Joint axes and signs from ROBOTIS-OP3-Common (URDF): every left/right pair mirrors with sign -1 (mirrored axes), head_pan -1, head_tilt itself. Speeds and torques: XM430-W350 at 12 V (46 rpm, 4.1 N m). -->
<Robot kmeFormat="1">
	<name>op3</name>
	<manufacturer>ROBOTIS</manufacturer>
	<type>OP3</type>
	<description>ROBOTIS OP3: 20 x XM430-W350, Dynamixel Protocol 2.0; values in servo id order (1 r_sho_pitch .. 20 head_tilt)</description>
	<model>../models/op3.xml</model>
	<limits>the joints' mechanical motion range as ROBOTIS Japan's OP3 joint table gives it, converted to the servos' direction (the URDF's own limits are placeholders)</limits>
	<JointNumber>20</JointNumber>

	<Chain name="Head" color="#C8A040" side="centre" row="0"/>
	<Chain name="LArm" color="#3F6FD8" side="left" row="1"/>
	<Chain name="RArm" color="#D8553F" side="right" row="1"/>
	<Chain name="LLeg" color="#2F9FC0" side="left" row="2"/>
	<Chain name="RLeg" color="#D8902F" side="right" row="2"/>

	<Joint>
		<name>head_pan</name>
		<minBound>-2.35619</minBound>
		<maxBound>2.35619</maxBound>
		<step>0.0</step>
		<color>#C8A040</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>18</indexOrder>
		<chain>Head</chain>
		<mirrorPartner>head_pan</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>head_tilt</name>
		<minBound>-2.35619</minBound>
		<maxBound>1.5708</maxBound>
		<step>0.0</step>
		<color>#C8A040</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>19</indexOrder>
		<chain>Head</chain>
		<mirrorPartner>head_tilt</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_sho_pitch</name>
		<minBound>-3.12414</minBound>
		<maxBound>3.12414</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>r_sho_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>1</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>r_sho_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_sho_roll</name>
		<minBound>-1.74533</minBound>
		<maxBound>2.0944</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>r_sho_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>3</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>r_sho_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_el</name>
		<minBound>-2.35619</minBound>
		<maxBound>2.35619</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>r_el</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>5</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>r_el</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_sho_pitch</name>
		<minBound>-3.12414</minBound>
		<maxBound>3.12414</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>l_sho_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>0</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>l_sho_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_sho_roll</name>
		<minBound>-2.0944</minBound>
		<maxBound>1.74533</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>l_sho_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>2</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>l_sho_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_el</name>
		<minBound>-2.35619</minBound>
		<maxBound>2.35619</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>l_el</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>4</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>l_el</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_hip_yaw</name>
		<minBound>-1.5708</minBound>
		<maxBound>0.785398</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_hip_yaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>7</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_hip_yaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_hip_roll</name>
		<minBound>-1.5708</minBound>
		<maxBound>0.785398</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_hip_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>9</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_hip_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_hip_pitch</name>
		<minBound>-2.35619</minBound>
		<maxBound>0.488692</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_hip_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>11</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_hip_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_knee</name>
		<minBound>-2.35619</minBound>
		<maxBound>2.58309</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_knee</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>13</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_knee</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_ank_pitch</name>
		<minBound>-0.488692</minBound>
		<maxBound>1.91986</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_ank_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>15</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_ank_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>l_ank_roll</name>
		<minBound>-1.39626</minBound>
		<maxBound>1.5708</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>r_ank_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>17</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>r_ank_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_hip_yaw</name>
		<minBound>-0.785398</minBound>
		<maxBound>1.5708</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_hip_yaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>6</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_hip_yaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_hip_roll</name>
		<minBound>-0.785398</minBound>
		<maxBound>1.5708</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_hip_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>8</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_hip_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_hip_pitch</name>
		<minBound>-0.488692</minBound>
		<maxBound>2.35619</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_hip_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>10</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_hip_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_knee</name>
		<minBound>-2.58309</minBound>
		<maxBound>2.35619</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_knee</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>12</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_knee</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_ank_pitch</name>
		<minBound>-1.91986</minBound>
		<maxBound>0.488692</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_ank_pitch</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>14</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_ank_pitch</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<Joint>
		<name>r_ank_roll</name>
		<minBound>-1.5708</minBound>
		<maxBound>1.39626</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>l_ank_roll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>16</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>l_ank_roll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.817</maxVelocity>
		<maxEffort>4.1</maxEffort>
		<stallTorque>4.1</stallTorque>
	</Joint>

	<!-- the soles, for balance (support polygon); bodies and geoms of data/models/op3.xml -->
	<Foot body="l_ank_roll_link" geom="l_sole"/>
	<Foot body="r_ank_roll_link" geom="r_sole"/>

	<!-- 20 x XM430-W350 on one Protocol 2.0 bus at 1 Mbaud; ids as ROBOTIS numbers them; joint angle 0 is
	     servo position 2048 (ROBOTIS OP3 home position), angles in the servos' own direction -->
	<hardware backend="dynamixel" device="/dev/ttyUSB0" baud="1000000" protocol="2.0" model="XM430-W350">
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
		<joint name="head_pan" id="19"/>
		<joint name="head_tilt" id="20"/>
	</hardware>
</Robot>
