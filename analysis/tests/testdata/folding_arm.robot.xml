<?xml version="1.0" encoding="UTF-8"?>
<Robot kmeFormat="1">
	<name>test-folding-arm</name>
	<model>folding_arm.xml</model>
	<JointNumber>2</JointNumber>
	<Chain name="Arm" color="#3F6FD8" side="centre" row="0"/>
	<Joint><name>j1</name><minBound>-0.5</minBound><maxBound>0.5</maxBound><indexOrder>0</indexOrder><chain>Arm</chain><mirrorPartner>j1</mirrorPartner><mirrorSign>-1</mirrorSign><maxVelocity>5</maxVelocity></Joint>
	<Joint><name>j2</name><minBound>-3</minBound><maxBound>3</maxBound><indexOrder>1</indexOrder><chain>Arm</chain><mirrorPartner>j2</mirrorPartner><mirrorSign>-1</mirrorSign><maxVelocity>5</maxVelocity></Joint>
</Robot>
