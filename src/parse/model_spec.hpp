// What the parse stage hands to derive: a validated model with its symbols created in one fixed
// order (GiNaC orders terms by creation order, so a fixed order keeps output reproducible) and the
// source location of everything a later stage may need to complain about.
#pragma once
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"

namespace maggi {

struct ExprField {
  GiNaC::ex value;
  std::string text;  // as written in the model file
  SourceLoc loc;
};

struct Coordinate {
  std::string name;
  SourceLoc loc;
  GiNaC::symbol q, qd, qdd;  // q, q' and q'' (the latter only appears in E_i(T))
};

struct Parameter {
  std::string name;
  SourceLoc loc;
  double default_value = 0;
  std::string default_text;  // as written, so emitted defaults are exact in long double too
  GiNaC::symbol sym;
};

struct Input {
  std::string name;
  SourceLoc loc;
  GiNaC::symbol sym;
};

struct Constraint {
  std::string name;  // may be empty
  ExprField expr;    // linear in the velocities (Eq. 4)
};

struct QuasiVelocity {
  std::string name;
  ExprField expr;  // a completing row of Eq. (19)
  GiNaC::symbol sym;
};

enum class Completion { quasi_velocities, dependent };

struct ModelSpec {
  std::string file;
  std::string name;
  std::string description;  // the header comment of the model file
  SourceLoc name_loc;
  GiNaC::symbol t;
  std::vector<Coordinate> coordinates;
  std::vector<Parameter> parameters;
  std::vector<Input> inputs;
  ExprField kinetic_energy;
  std::vector<Constraint> constraints;
  std::vector<ExprField> generalized_forces;  // one per coordinate (0 where the file gives none)
  Completion completion = Completion::quasi_velocities;
  std::vector<QuasiVelocity> quasi_velocities;  // Completion::quasi_velocities
  std::vector<int> dependent;                   // Completion::dependent: coordinate indices
  std::vector<SourceLoc> dependent_locs;
  SourceLoc completion_loc;

  int n() const { return static_cast<int>(coordinates.size()); }
  int m() const { return static_cast<int>(constraints.size()); }
};

}  // namespace maggi
