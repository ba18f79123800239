<?xml version="1.0" encoding="UTF-8"?>
<!-- the test arm's description: elbow through <modelJoint> with the opposite sign -->
<Robot kmeFormat="1">
	<name>test-arm</name>
	<model>arm.xml</model>
	<JointNumber>6</JointNumber>
	<Chain name="Arm" color="#3F6FD8" side="centre" row="1"/>
	<Joint><name>shoulder_yaw</name><minBound>-3</minBound><maxBound>3</maxBound><indexOrder>0</indexOrder><chain>Arm</chain><mirrorPartner>shoulder_yaw</mirrorPartner><mirrorSign>-1</mirrorSign></Joint>
	<Joint><name>shoulder_pitch</name><minBound>-1.8</minBound><maxBound>1.8</maxBound><indexOrder>1</indexOrder><chain>Arm</chain><mirrorPartner>shoulder_pitch</mirrorPartner><mirrorSign>1</mirrorSign></Joint>
	<Joint><name>elbow_flex</name><minBound>0</minBound><maxBound>2.6</maxBound><indexOrder>2</indexOrder><chain>Arm</chain><mirrorPartner>elbow_flex</mirrorPartner><mirrorSign>1</mirrorSign><modelJoint sign="-1">elbow</modelJoint></Joint>
	<Joint><name>wrist_roll</name><minBound>-2.5</minBound><maxBound>2.5</maxBound><indexOrder>3</indexOrder><chain>Arm</chain><mirrorPartner>wrist_roll</mirrorPartner><mirrorSign>-1</mirrorSign></Joint>
	<Joint><name>wrist_pitch</name><minBound>-1.7</minBound><maxBound>1.7</maxBound><indexOrder>4</indexOrder><chain>Arm</chain><mirrorPartner>wrist_pitch</mirrorPartner><mirrorSign>1</mirrorSign></Joint>
	<Joint><name>wrist_yaw</name><minBound>-2.5</minBound><maxBound>2.5</maxBound><indexOrder>5</indexOrder><chain>Arm</chain><mirrorPartner>wrist_yaw</mirrorPartner><mirrorSign>-1</mirrorSign></Joint>
</Robot>
