#pragma once
// radio.survey in a scenario (rftaxis/experiment/survey_field.hpp): reading its keys, and building
// the nodes' measured fields once the nodes and the world are known.
#include "rftaxis/experiment/scenario.hpp"
#include "yaml_reader.hpp"

namespace rftaxis::experiment::detail {

/// Reads and checks radio.survey's keys (finish()es the reader).
SurveyFieldSpec read_survey_spec(const MapReader& survey);
/// Fits and kriges every scenario node the survey has; sets s.channel.measured and s.survey_nodes.
/// `survey` is radio.survey's reader (for the lines of errors).
/// With a cache, fields built for the same inputs before are shared, not rebuilt.
void attach_survey_fields(const MapReader& survey, Scenario& s, SurveyFieldCache* cache = nullptr);

}  // namespace rftaxis::experiment::detail
