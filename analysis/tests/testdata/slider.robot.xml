<?xml version="1.0" encoding="UTF-8"?>
<!-- the slider's description: one slide joint (metres), torque ratings in N -->
<Robot kmeFormat="1">
	<name>test-slider</name>
	<model>slider.xml</model>
	<JointNumber>1</JointNumber>
	<Chain name="Body" color="#3F6FD8" side="centre" row="0"/>
	<Joint><name>slide</name><minBound>-0.1</minBound><maxBound>0.1</maxBound><indexOrder>0</indexOrder><chain>Body</chain><mirrorPartner>slide</mirrorPartner><mirrorSign>-1</mirrorSign><maxVelocity>5</maxVelocity><maxEffort>40</maxEffort><nominalTorque>5</nominalTorque><stallTorque>30</stallTorque></Joint>
	<Foot body="foot" geom="sole"/>
</Robot>
