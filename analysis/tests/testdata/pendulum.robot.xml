<?xml version="1.0" encoding="UTF-8"?>
<Robot kmeFormat="1">
	<name>test-pendulum</name>
	<model>pendulum.xml</model>
	<JointNumber>1</JointNumber>
	<Chain name="Arm" color="#3F6FD8" side="centre" row="0"/>
	<Joint><name>swing</name><minBound>-3</minBound><maxBound>3</maxBound><indexOrder>0</indexOrder><chain>Arm</chain><mirrorPartner>swing</mirrorPartner><mirrorSign>1</mirrorSign><rest>-1.5707963</rest><maxVelocity>6</maxVelocity><maxEffort>2</maxEffort><nominalTorque>0.5</nominalTorque><stallTorque>1.5</stallTorque></Joint>
</Robot>
