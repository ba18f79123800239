<?xml version="1.0" encoding="UTF-8" ?>
<!-- KME test fixture (Apache-2.0), written for KME in the original KME config format with its quirks; see README.md beside it -->
<Robot>
	<manufacturer>Aldebaran-Robotics</manufacturer>

	<type>Nao-Academics</type>
	
	<JointNumber>26</JointNumber>

	<Joint>
		<name>HeadYaw</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>60</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>0</indexOrder>
	</Joint>

	<Joint>
		<name>LShoulderPitch</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>36</color>
		<coupledWith>RShoulderPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>2</indexOrder>
	</Joint>

	<Joint>
		<name>LShoulderRoll</name>
		<minBound>0.0</minBound>
		<maxBound>1.32645</maxBound>
		<step>0.0</step>
		<color>36</color>
		<coupledWith>RShoulderRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>3</indexOrder>
	</Joint>

	<Joint>
		<name>LElbowYaw</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>36</color>
		<coupledWith>RElbowYaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>4</indexOrder>
	</Joint>

	<Joint>
		<name>LElbowRoll</name>
		<minBound>-1.54462</minBound>
		<maxBound>0.0</maxBound>
		<step>0.0</step>
		<color>36</color>
		<coupledWith>RElbowRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>5</indexOrder>
	</Joint>

	<Joint>
		<name>LWristYaw</name>
		<minBound>-1.82387</minBound>
		<maxBound>1.82387</maxBound>
		<step>0.0</step>
		<color>36</color>
		<coupledWith>RWristYaw</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>6</indexOrder>
	</Joint>

	<Joint>
		<name>LHand</name>
		<minBound>0.0</minBound>
		<maxBound>1.0</maxBound>
		<step>0.0</step>
		<color>36</color>
		<coupledWith>RHand</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>7</indexOrder>
	</Joint>

	<Joint>
		<name>LHipYawPitch</name>
		<minBound>-1.14529</minBound>
		<maxBound>0.740718</maxBound>
		<step>0.0</step>
		<color>88</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>8</indexOrder>
	</Joint>

	<Joint>
		<name>LHipRoll</name>
		<minBound>-0.379435</minBound>
		<maxBound>0.79046</maxBound>
		<step>0.0</step>
		<color>88</color>
		<coupledWith>RHipRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>9</indexOrder>
	</Joint>

	<Joint>
		<name>LHipPitch</name>
		<minBound>-1.53589</minBound>
		<maxBound>0.48398</maxBound>
		<step>0.0</step>
		<color>88</color>
		<coupledWith>RHipPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>10</indexOrder>
	</Joint>

	<Joint>
		<name>LKneePitch</name>
		<minBound>-0.0923279</minBound>
		<maxBound>2.11255</maxBound>
		<step>0.0</step>
		<color>88</color>
		<coupledWith>RKneePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>11</indexOrder>
	</Joint>

	<Joint>
		<name>LAnklePitch</name>
		<minBound>-1.18944</minBound>
		<maxBound>0.922581</maxBound>
		<step>0.0</step>
		<color>88</color>
		<coupledWith>RAnklePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>12</indexOrder>
	</Joint>

	<Joint>
		<name>LAnkleRoll</name>
		<minBound>-0.397761</minBound>
		<maxBound>0.768992</maxBound>
		<step>0.0</step>
		<color>88</color>
		<coupledWith>RAnkleRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>13</indexOrder>
	</Joint>

	<Joint>
		<name>HeadPitch</name>
		<minBound>-0.671952</minBound>
		<maxBound>0.514872</maxBound>
		<step>0.0</step>
		<color>60</color>
		<coupledWith>None</coupledWith>
		<couplingType>None</couplingType>
		<indexOrder>1</indexOrder>
	</Joint>

	<Joint>
		<name>RShoulderPitch</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>152</color>
		<coupledWith>LShoulderPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>20</indexOrder>
	</Joint>

	<Joint>
		<name>RShoulderRoll</name>
		<minBound>-1.32645</minBound>
		<maxBound>0.0</maxBound>
		<step>0.0</step>
		<color>152</color>
		<coupledWith>LShoulderRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>21</indexOrder>
	</Joint>

	<Joint>
		<name>RElbowYaw</name>
		<minBound>-2.08567</minBound>
		<maxBound>2.08567</maxBound>
		<step>0.0</step>
		<color>152</color>
		<coupledWith>LElbowYaw</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>22</indexOrder>
	</Joint>

	<Joint>
		<name>RElbowRoll</name>
		<minBound>0.0</minBound>
		<maxBound>1.54462</maxBound>
		<step>0.0</step>
		<color>152</color>
		<coupledWith>LElbowRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>23</indexOrder>
	</Joint>

	<Joint>
		<name>RWristYaw</name>
		<minBound>-1.82387</minBound>
		<maxBound>1.82387</maxBound>
		<step>0.0</step>
		<color>152</color>
		<coupledWith>LWristYaw</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>24</indexOrder>
	</Joint>

	<Joint>
		<name>RHand</name>
		<minBound>0.0</minBound>
		<maxBound>1.0</maxBound>
		<step>0.0</step>
		<color>152</color>
		<coupledWith>LHand</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>25</indexOrder>
	</Joint>

	<Joint>
		<name>RHipYawPitch</name>
		<minBound>-1.14529</minBound>
		<maxBound>0.740718</maxBound>
		<step>0.0</step>
		<color>248</color>
		<coupledWith>None</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>14</indexOrder>
	</Joint>

	<Joint>
		<name>RHipRoll</name>
		<minBound>-0.79046</minBound>
		<maxBound>0.379435</maxBound>
		<step>0.0</step>
		<color>248</color>
		<coupledWith>LHipRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>15</indexOrder>
	</Joint>

	<Joint>
		<name>RHipPitch</name>
		<minBound>-1.53589</minBound>
		<maxBound>0.48398</maxBound>
		<step>0.0</step>
		<color>248</color>
		<coupledWith>LHipPitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>16</indexOrder>
	</Joint>

	<Joint>
		<name>RKneePitch</name>
		<minBound>-0.0923279</minBound>
		<maxBound>2.11255</maxBound>
		<step>0.0</step>
		<color>248</color>
		<coupledWith>LKneePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>17</indexOrder>
	</Joint>

	<Joint>
		<name>RAnklePitch</name>
		<minBound>-1.1863</minBound>
		<maxBound>0.932006</maxBound>
		<step>0.0</step>
		<color>248</color>
		<coupledWith>LAnklePitch</coupledWith>
		<couplingType>coupled</couplingType>
		<indexOrder>18</indexOrder>
	</Joint>

	<Joint>
		<name>RAnkleRoll</name>
		<minBound>-0.768992</minBound>
		<maxBound>0.397761</maxBound>
		<step>0.0</step>
		<color>248</color>
		<coupledWith>LAnkleRoll</coupledWith>
		<couplingType>mirrored</couplingType>
		<indexOrder>19</indexOrder>
	</Joint>

</Robot>
