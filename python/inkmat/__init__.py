from ._inkmat import *
