//! Hand-written bindings to IPOPT's C interface (`IpStdCInterface.h` of IPOPT
//! 3.11, Debian's `coinor-libipopt-dev`), linked dynamically by `build.rs` when
//! the `ipopt` feature is on. Only what [`super::ipopt`] uses is declared; the
//! signatures were transcribed from `/usr/include/coin/IpStdCInterface.h` 3.11.9
//! (`Number` = double, `Index` = `Int` = `Bool` = int, the return status a C enum).
//!
//! Everything here is `unsafe` to call; the safe wrapper is [`super::ipopt::solve`].

#![allow(non_snake_case)]

use std::os::raw::{c_char, c_double, c_int, c_void};

pub type Number = c_double;
pub type Index = c_int;
pub type Int = c_int;
pub type Bool = c_int;
pub type UserDataPtr = *mut c_void;

pub const TRUE: Bool = 1;
pub const FALSE: Bool = 0;

/// Opaque `struct IpoptProblemInfo`.
#[repr(C)]
pub struct IpoptProblemInfo {
    _private: [u8; 0],
}
pub type IpoptProblem = *mut IpoptProblemInfo;

pub type EvalF = extern "C" fn(Index, *mut Number, Bool, *mut Number, UserDataPtr) -> Bool;
pub type EvalGradF = extern "C" fn(Index, *mut Number, Bool, *mut Number, UserDataPtr) -> Bool;
pub type EvalG = extern "C" fn(Index, *mut Number, Bool, Index, *mut Number, UserDataPtr) -> Bool;
pub type EvalJacG = extern "C" fn(
    Index,
    *mut Number,
    Bool,
    Index,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    UserDataPtr,
) -> Bool;
pub type EvalH = extern "C" fn(
    Index,
    *mut Number,
    Bool,
    Number,
    Index,
    *mut Number,
    Bool,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    UserDataPtr,
) -> Bool;
/// (alg_mod, iter_count, obj_value, inf_pr, inf_du, mu, d_norm,
/// regularization_size, alpha_du, alpha_pr, ls_trials, user_data); FALSE stops.
pub type IntermediateCb = extern "C" fn(
    Index,
    Index,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Index,
    UserDataPtr,
) -> Bool;

/// `enum ApplicationReturnStatus` (IpReturnCodes_inc.h; not all are matched).
#[allow(dead_code)]
pub mod status {
    pub const SOLVE_SUCCEEDED: i32 = 0;
    pub const SOLVED_TO_ACCEPTABLE_LEVEL: i32 = 1;
    pub const INFEASIBLE_PROBLEM_DETECTED: i32 = 2;
    pub const SEARCH_DIRECTION_BECOMES_TOO_SMALL: i32 = 3;
    pub const DIVERGING_ITERATES: i32 = 4;
    pub const USER_REQUESTED_STOP: i32 = 5;
    pub const FEASIBLE_POINT_FOUND: i32 = 6;
    pub const MAXIMUM_ITERATIONS_EXCEEDED: i32 = -1;
    pub const RESTORATION_FAILED: i32 = -2;
    pub const ERROR_IN_STEP_COMPUTATION: i32 = -3;
    pub const MAXIMUM_CPUTIME_EXCEEDED: i32 = -4;
    pub const INVALID_NUMBER_DETECTED: i32 = -13;
}

extern "C" {
    /// Bounds arrays are copied; values ≤ −1e19 / ≥ 1e19 mean ±∞. Returns NULL on
    /// bad sizes.
    pub fn CreateIpoptProblem(
        n: Index,
        x_L: *mut Number,
        x_U: *mut Number,
        m: Index,
        g_L: *mut Number,
        g_U: *mut Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: EvalF,
        eval_g: EvalG,
        eval_grad_f: EvalGradF,
        eval_jac_g: EvalJacG,
        eval_h: EvalH,
    ) -> IpoptProblem;
    pub fn FreeIpoptProblem(ipopt_problem: IpoptProblem);
    /// The strings are only read (the header lacks `const`). FALSE = unknown option
    /// or bad value.
    pub fn AddIpoptStrOption(p: IpoptProblem, keyword: *mut c_char, val: *mut c_char) -> Bool;
    pub fn AddIpoptNumOption(p: IpoptProblem, keyword: *mut c_char, val: Number) -> Bool;
    pub fn AddIpoptIntOption(p: IpoptProblem, keyword: *mut c_char, val: Int) -> Bool;
    pub fn SetIntermediateCallback(p: IpoptProblem, cb: IntermediateCb) -> Bool;
    /// `x` in: start, out: solution; `g`, `obj_val`, multipliers out (may be NULL).
    /// `user_data` is passed unchanged to every callback.
    pub fn IpoptSolve(
        p: IpoptProblem,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_L: *mut Number,
        mult_x_U: *mut Number,
        user_data: UserDataPtr,
    ) -> c_int;
}
