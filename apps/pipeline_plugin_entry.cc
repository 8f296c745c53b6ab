// The plugin's one entry point: the table of its point-cloud stages (pipeline.h).
#include "apps/pipeline.h"

extern "C" __attribute__((visibility("default"))) const fcgrasp::apps::PipelineFunctions*
fcgrasp_pipeline_functions() {
  return &fcgrasp::apps::LinkedPipeline();
}
