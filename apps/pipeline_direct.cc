// Pipeline() for programs that link the point-cloud stages (the tests).
#include "apps/pipeline.h"

namespace fcgrasp::apps {

const PipelineFunctions& Pipeline() { return LinkedPipeline(); }

}  // namespace fcgrasp::apps
