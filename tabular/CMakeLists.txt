# mdnpg::tabular — the exact oracle: models, policies, exact calculus, enumeration.
# It samples nothing and depends on no other mdnpg component.
mdnpg_add_library(mdnpg_tabular tabular
  SOURCES
    src/error.cpp
    src/mdp.cpp
    src/multi_agent.cpp
    src/factored.cpp
    src/policy.cpp
    src/exact_double.cpp
    src/exact_long_double.cpp
    src/exact_quad.cpp
    src/enumeration.cpp
    src/environments.cpp
    src/model_io.cpp
    src/cassandra.cpp
    src/json_input.cpp
    src/memory.cpp
  DEPS Boost::headers nlohmann_json::nlohmann_json)
