#include "plantkit/data_formats/mtg.h"

namespace plantkit {

const char* ToString(MtgEdge edge) {
  switch (edge) {
    case MtgEdge::kSuccessor:
      return "<";
    case MtgEdge::kBranch:
      return "+";
    case MtgEdge::kNone:
      break;
  }
  return "";
}

Status ParseMtg(const std::string&,
                const std::string& source_name,
                MtgDocument*) {
  return Status::Internal(source_name + ": MTG reader not implemented yet");
}

Status ReadMtg(const std::string& path, MtgDocument*) {
  return Status::Internal(path + ": MTG reader not implemented yet");
}

}  // namespace plantkit
