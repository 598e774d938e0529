"""Run with PYTHONPATH at an installed prefix's site-packages: prints where backsub was imported
from and the largest difference between back-substitution and Householder QR derivatives."""

import os
import sys

import numpy as np

import backsub

sc = backsub.load(sys.argv[1])
x = sc.initial_state()
print(os.path.dirname(backsub.__file__))
print(float(np.max(np.abs(sc.derivatives(x) - sc.derivatives(x, method="householder-qr")))))
