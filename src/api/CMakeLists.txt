# The public API every front end calls (api/api.h); JSON forms in api/json.h.
topomatch_layer(api DEPS topomatch_render topomatch_db topomatch_match topomatch_reeb nlohmann_json::nlohmann_json)
target_link_libraries(topomatch_api PRIVATE TBB::tbb fmt::fmt)
