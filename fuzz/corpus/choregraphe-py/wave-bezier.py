# Choregraphe bezier export in Python.
# (written for KME's tests: a short wave of a NAO, keys per joint at their own times)
from naoqi import ALProxy
names = list()
times = list()
keys = list()

names.append("HeadYaw")
times.append([0.40000, 1.20000, 2.00000])
keys.append([[0.00000, [3, -0.13333, 0.00000], [3, 0.26667, 0.00000]], [0.50000, [3, -0.26667, 0.00000], [3, 0.26667, 0.00000]], [-0.20000, [3, -0.26667, 0.00000], [3, 0.00000, 0.00000]]])

names.append("LShoulderPitch")
times.append([0.40000, 1.20000, 2.00000])
keys.append([[1.50000, [3, -0.13333, 0.00000], [3, 0.26667, 0.00000]], [0.60000, [3, -0.26667, 0.15000], [3, 0.26667, -0.15000]], [0.20000, [3, -0.26667, 0.00000], [3, 0.00000, 0.00000]]])

names.append("RShoulderPitch")
times.append([0.40000, 0.80000, 1.60000, 2.00000])
keys.append([[1.00000, [3, -0.13333, 0.00000], [3, 0.13333, 0.00000]], [1.05000, [3, -0.13333, -0.05000], [3, 0.26667, 0.10000]], [1.40000, [3, -0.26667, 0.00000], [3, 0.13333, 0.00000]], [1.20000, [3, -0.13333, 0.00000], [3, 0.00000, 0.00000]]])

names.append("LHand")
times.append([1.20000, 2.00000])
keys.append([[0.20000, [3, -0.40000, 0.00000], [3, 0.26667, 0.00000]], [0.90000, [3, -0.26667, 0.00000], [3, 0.00000, 0.00000]]])

names.append("LHipYawPitch")
times.append([0.40000, 2.00000])
keys.append([[-0.10000, [3, -0.13333, 0.00000], [3, 0.53333, 0.00000]], [-0.20000, [3, -0.53333, 0.00000], [3, 0.00000, 0.00000]]])

try:
  # outside Choregraphe: ALProxy("ALMotion", "<robot address>", 9559)
  motion = ALProxy("ALMotion")
  motion.angleInterpolationBezier(names, times, keys)
except BaseException, err:
  print err
