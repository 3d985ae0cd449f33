#include "interlock/core/specimen.hpp"

namespace interlock {

const char* bond_class_key(BondClass c) {
  switch (c) {
  case BondClass::AlongMD: return "md";
  case BondClass::AlongCMD: return "cmd";
  case BondClass::AlongDiag: return "diag";
  case BondClass::CrossRib: return "cross";
  case BondClass::Vertical: return "vertical";
  case BondClass::Junction: return "junction";
  }
  return "?";
}

const char* family_name(Family f) {
  switch (f) {
  case Family::None: return "none";
  case Family::MD: return "MD";
  case Family::CMD: return "CMD";
  case Family::DiagA: return "diagA";
  case Family::DiagB: return "diagB";
  }
  return "?";
}

} // namespace interlock
