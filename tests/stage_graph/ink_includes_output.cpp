// A back-edge: the ink stage may not read the output stage. Building this must fail (CTest
// StageGraph.BackEdgeIsABuildError).
#include <inkmat/output/drawing_writer.h>
