<?xml version="1.0" encoding="UTF-8"?>
<!-- KME robot description (kmeFormat 1, a superset of the original KME robot config;
     see docs/formats.md). Limits, speeds and efforts: Aldebaran documentation and the
     ros-naoqi URDF, as collected in robot-facts.md; mirror map as B-Human and HULKs use it. -->
<Robot kmeFormat="1">
	<name>nao-v6</name>
	<manufacturer>Aldebaran-Robotics</manufacturer>
	<type>Nao-V6</type>
	<description>Nao V6 (H25) through LoLA: 25 values in LoLA order (one HipYawPitch motor, named LHipYawPitch)</description>
	<model>../models/nao.xml</model>
	<limits>documented Nao H25 joint limits (Aldebaran, ros-naoqi URDF) are enforced; no original KME config exists for this robot</limits>
	<JointNumber>25</JointNumber>

	<Chain name="Head" color="#C8A040" side="centre" row="0"/>
	<Chain name="LArm" color="#3F6FD8" side="left" row="1"/>
	<Chain name="RArm" color="#D8553F" side="right" row="1"/>
	<Chain name="LLeg" color="#2F9FC0" side="left" row="2"/>
	<Chain name="RLeg" color="#D8902F" side="right" row="2"/>

	<Joint>
		<name>HeadYaw</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>#C8A040</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>0</indexOrder>
		<chain>Head</chain>
		<mirrorPartner>HeadYaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>8.26797</maxVelocity>
		<maxEffort>1.547</maxEffort>
	</Joint>

	<Joint>
		<name>HeadPitch</name>
		<minBound>-0.671952</minBound>
		<maxBound>0.514872</maxBound>
		<step>0.0</step>
		<color>#C8A040</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>1</indexOrder>
		<chain>Head</chain>
		<mirrorPartner>HeadPitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>7.19407</maxVelocity>
		<maxEffort>1.532</maxEffort>
	</Joint>

	<Joint>
		<name>LShoulderPitch</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>RShoulderPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>2</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>RShoulderPitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>1.4</rest>
		<maxVelocity>8.26797</maxVelocity>
		<maxEffort>1.329</maxEffort>
	</Joint>

	<Joint>
		<name>LShoulderRoll</name>
		<minBound>-0.314159</minBound>
		<maxBound>1.32645</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>RShoulderRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>3</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>RShoulderRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.2</rest>
		<maxVelocity>7.19407</maxVelocity>
		<maxEffort>1.7835</maxEffort>
	</Joint>

	<Joint>
		<name>LElbowYaw</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>RElbowYaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>4</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>RElbowYaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>-1.2</rest>
		<maxVelocity>8.26797</maxVelocity>
		<maxEffort>1.547</maxEffort>
	</Joint>

	<Joint>
		<name>LElbowRoll</name>
		<minBound>-1.54462</minBound>
		<maxBound>-0.0349066</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>RElbowRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>5</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>RElbowRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>-0.5</rest>
		<maxVelocity>7.19407</maxVelocity>
		<maxEffort>1.532</maxEffort>
	</Joint>

	<Joint>
		<name>LWristYaw</name>
		<minBound>-1.82387</minBound>
		<maxBound>1.82387</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>RWristYaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>6</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>RWristYaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>24.6229</maxVelocity>
		<maxEffort>0.4075</maxEffort>
	</Joint>

	<Joint>
		<name>LHand</name>
		<minBound>0.0</minBound>
		<maxBound>1.0</maxBound>
		<step>0.0</step>
		<color>#3F6FD8</color>
		<coupledWith>RHand</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>23</indexOrder>
		<chain>LArm</chain>
		<mirrorPartner>RHand</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>8.33</maxVelocity>
		<maxEffort>0.292</maxEffort>
	</Joint>

	<Joint>
		<name>RShoulderPitch</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>LShoulderPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>18</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>LShoulderPitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>1.4</rest>
		<maxVelocity>8.26797</maxVelocity>
		<maxEffort>1.329</maxEffort>
	</Joint>

	<Joint>
		<name>RShoulderRoll</name>
		<minBound>-1.32645</minBound>
		<maxBound>0.314159</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>LShoulderRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>19</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>LShoulderRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>-0.2</rest>
		<maxVelocity>7.19407</maxVelocity>
		<maxEffort>1.7835</maxEffort>
	</Joint>

	<Joint>
		<name>RElbowYaw</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>LElbowYaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>20</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>LElbowYaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>1.2</rest>
		<maxVelocity>8.26797</maxVelocity>
		<maxEffort>1.547</maxEffort>
	</Joint>

	<Joint>
		<name>RElbowRoll</name>
		<minBound>0.0349066</minBound>
		<maxBound>1.54462</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>LElbowRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>21</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>LElbowRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.5</rest>
		<maxVelocity>7.19407</maxVelocity>
		<maxEffort>1.532</maxEffort>
	</Joint>

	<Joint>
		<name>RWristYaw</name>
		<minBound>-1.82387</minBound>
		<maxBound>1.82387</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>LWristYaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>22</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>LWristYaw</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>24.6229</maxVelocity>
		<maxEffort>0.4075</maxEffort>
	</Joint>

	<Joint>
		<name>RHand</name>
		<minBound>0.0</minBound>
		<maxBound>1.0</maxBound>
		<step>0.0</step>
		<color>#D8553F</color>
		<coupledWith>LHand</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>24</indexOrder>
		<chain>RArm</chain>
		<mirrorPartner>LHand</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>8.33</maxVelocity>
		<maxEffort>0.292</maxEffort>
	</Joint>

	<Joint>
		<name>LHipYawPitch</name>
		<minBound>-1.14529</minBound>
		<maxBound>0.740718</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>7</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>LHipYawPitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.16174</maxVelocity>
		<maxEffort>3.348</maxEffort>
	</Joint>

	<Joint>
		<name>LHipRoll</name>
		<minBound>-0.379435</minBound>
		<maxBound>0.79046</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>RHipRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>8</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>RHipRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.16174</maxVelocity>
		<maxEffort>3.348</maxEffort>
	</Joint>

	<Joint>
		<name>LHipPitch</name>
		<minBound>-1.53589</minBound>
		<maxBound>0.48398</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>RHipPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>9</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>RHipPitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>-0.45</rest>
		<maxVelocity>6.40239</maxVelocity>
		<maxEffort>3.023</maxEffort>
	</Joint>

	<Joint>
		<name>LKneePitch</name>
		<minBound>-0.0923279</minBound>
		<maxBound>2.11255</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>RKneePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>10</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>RKneePitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.9</rest>
		<maxVelocity>6.40239</maxVelocity>
		<maxEffort>3.023</maxEffort>
	</Joint>

	<Joint>
		<name>LAnklePitch</name>
		<minBound>-1.18944</minBound>
		<maxBound>0.922581</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>RAnklePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>11</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>RAnklePitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>-0.45</rest>
		<maxVelocity>6.40239</maxVelocity>
		<maxEffort>3.023</maxEffort>
	</Joint>

	<Joint>
		<name>LAnkleRoll</name>
		<minBound>-0.397761</minBound>
		<maxBound>0.768992</maxBound>
		<step>0.0</step>
		<color>#2F9FC0</color>
		<coupledWith>RAnkleRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>12</indexOrder>
		<chain>LLeg</chain>
		<mirrorPartner>RAnkleRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.16174</maxVelocity>
		<maxEffort>3.348</maxEffort>
	</Joint>

	<Joint>
		<name>RHipRoll</name>
		<minBound>-0.79046</minBound>
		<maxBound>0.379435</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>LHipRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>13</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>LHipRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.16174</maxVelocity>
		<maxEffort>3.348</maxEffort>
	</Joint>

	<Joint>
		<name>RHipPitch</name>
		<minBound>-1.53589</minBound>
		<maxBound>0.48398</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>LHipPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>14</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>LHipPitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>-0.45</rest>
		<maxVelocity>6.40239</maxVelocity>
		<maxEffort>3.023</maxEffort>
	</Joint>

	<Joint>
		<name>RKneePitch</name>
		<minBound>-0.0923279</minBound>
		<maxBound>2.11255</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>LKneePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>15</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>LKneePitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>0.9</rest>
		<maxVelocity>6.40239</maxVelocity>
		<maxEffort>3.023</maxEffort>
	</Joint>

	<Joint>
		<name>RAnklePitch</name>
		<minBound>-1.1863</minBound>
		<maxBound>0.932006</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>LAnklePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>16</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>LAnklePitch</mirrorPartner>
		<mirrorSign>1</mirrorSign>
		<rest>-0.45</rest>
		<maxVelocity>6.40239</maxVelocity>
		<maxEffort>3.023</maxEffort>
	</Joint>

	<Joint>
		<name>RAnkleRoll</name>
		<minBound>-0.768992</minBound>
		<maxBound>0.397761</maxBound>
		<step>0.0</step>
		<color>#D8902F</color>
		<coupledWith>LAnkleRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>17</indexOrder>
		<chain>RLeg</chain>
		<mirrorPartner>LAnkleRoll</mirrorPartner>
		<mirrorSign>-1</mirrorSign>
		<rest>0.0</rest>
		<maxVelocity>4.16174</maxVelocity>
		<maxEffort>3.348</maxEffort>
	</Joint>

	<!-- the soles, for balance (support polygon) -->
	<Foot body="LFoot" geom="l_sole"/>
	<Foot body="RFoot" geom="r_sole"/>
	<!-- LoLA, the V6's low-level socket: a sensor packet every 12 ms, one answer each (docs/hardware.md).
	     LoLA cannot hold the robot without answers: when kme-server stops, it holds hold_time seconds,
	     then stiffness ramps to 0 (the robot goes limp: sit it down first) -->
	<hardware backend="lola" device="/tmp/robocup">
		<param name="hold_time">0.5</param>
	</hardware>
</Robot>
