// The control of StageGraph.BackEdgeIsABuildError: the same target set-up, a forward edge.
#include <inkmat/abstraction/abstraction.h>
