# Choregraphe simplified export in Python.
# (written for KME's tests: the keys of wave-bezier.py as plain angles, some changed)
from naoqi import ALProxy
names = list()
times = list()
keys = list()

names.append("HeadYaw")
times.append([0.40000, 1.20000, 2.00000])
keys.append([0.00000, 0.50000, -0.20000])

names.append("LShoulderPitch")
times.append([0.40000, 1.20000, 2.00000])
keys.append([1.50000, 1.00000, 0.20000])

names.append("RShoulderPitch")
times.append([0.40000, 0.80000, 1.60000, 2.00000])
keys.append([1.00000, 1.05000, 2.00000, 1.50000])

try:
  motion = ALProxy("ALMotion")
  motion.angleInterpolation(names, keys, times, True)
except BaseException, err:
  print err
