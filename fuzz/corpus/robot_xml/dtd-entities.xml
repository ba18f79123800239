<?xml version="1.0"?>
<!DOCTYPE Robot [<!ENTITY j "HeadYaw">]>
<Robot><JointNumber>2</JointNumber><Joint><name>&j;</name><minBound>-1</minBound><maxBound>1</maxBound><indexOrder>1e300</indexOrder><maxVelocity>1e-300</maxVelocity></Joint><Joint><name>LX</name><minBound>-1.7e308</minBound><maxBound>1</maxBound><color>12</color><coupledWith>&j;</coupledWith><couplingType>mirrored</couplingType><indexOrder>0</indexOrder></Joint><DefaultCoupling left="LX" right="&j;" type="matching"/></Robot>
