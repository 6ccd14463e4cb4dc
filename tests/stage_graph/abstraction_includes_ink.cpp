// A back-edge: the abstraction may not read the ink engine. Building this must fail.
#include <inkmat/ink/drawing.h>
