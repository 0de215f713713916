//! Evaluation: library functions against their definitions, recursion and
//! its limit, lazy arguments, functions passed as arguments (rayinit.cal's
//! `dot(D, N)`), per-ray variables, `arg(n)`, and the exact text of every
//! compile-time and run-time error.

use super::*;

fn program(text: &str) -> Program {
    let mut p = Program::new();
    p.load(text, "t.cal").unwrap();
    p
}

fn eval_with(p: &Program, root: &str, host: &dyn Host) -> (f64, State) {
    let c = p.compile(&[(root, "root")]).unwrap();
    let mut st = State::new(&c);
    let v = c.eval(0, &mut st, host);
    (v, st)
}

fn compile_error(p: &Program, root: &str) -> String {
    p.compile(&[(root, "root")]).unwrap_err().to_string()
}

#[test]
fn library_functions() {
    let p = Program::new();
    let v = |e: &str| eval_with(&p, e, &()).0;
    assert_eq!(v("select(0, 5, 6, 7)"), 3.0);
    assert_eq!(v("select(2, 5, 6, 7)"), 6.0);
    assert_eq!(v("select(2.4, 5, 6, 7)"), 6.0);
    assert_eq!(v("min(3, -1, 2)"), -1.0);
    assert_eq!(v("max(3, -1, 2)"), 3.0);
    assert_eq!(v("if(0, 1, 2)"), 2.0, "0 is not true: only > 0 is");
    assert_eq!(v("atan2(1, 1)"), std::f64::consts::FRAC_PI_4);
    assert_eq!(v("floor(-1.5) + ceil(1.2)"), 0.0);
    assert!((v("erf(0.5)") - 0.520_499_877_813_046_5).abs() < 1e-15);
    assert!((v("erfc(0.5)") - 0.479_500_122_186_953_5).abs() < 1e-15);
    assert_eq!(v("log10(1000)"), 3.0);
    let r = v("rand(0.3)");
    assert!((0.0..1.0).contains(&r));
    assert_eq!(r, library::rand(0.3));
    assert_ne!(v("rand(0.3)"), v("rand(0.31)"));
}

#[test]
fn radiance_warnings_give_zero_and_are_counted() {
    let p = program("x = 1 / Px; y = sqrt(Px - 1); z = (Px - 8) ^ 0.5;");
    for (root, what) in [
        ("x", "division by zero"),
        ("y", "domain error"),
        ("z", "illegal power"),
    ] {
        let (v, st) = eval_with(&p, root, &());
        assert_eq!(
            (v, st.warnings, st.first_warning),
            (0.0, 1, Some(what)),
            "{root}"
        );
    }
    let (_, st) = eval_with(&p, "select(Px + 5, 1, 2)", &());
    assert_eq!(st.first_warning, Some("domain error"));
}

#[test]
fn recursion_and_lazy_if() {
    let p = program(
        "fact(n) = if(n - .5, n * fact(n - 1), 1); fib(n) = if(n - 1.5, fib(n-1) + fib(n-2), 1);",
    );
    assert_eq!(eval_with(&p, "fact(10)", &()).0, 3_628_800.0);
    assert_eq!(eval_with(&p, "fib(20)", &()).0, 10946.0);
    let (v, st) = eval_with(&p, "if(1, 2, 1/Px)", &());
    assert_eq!(
        (v, st.warnings),
        (2.0, 0),
        "the branch not taken is not evaluated"
    );
}

#[test]
fn recursion_past_the_limit_is_an_error_not_a_crash() {
    // On a 2 MB stack, the size of a render thread's.
    let out = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(|| {
            let p = program("f(n) = f(n + 1) + 1; a = b2 + 1; b2 = g(1); g(x) = a;");
            let (v, st) = eval_with(&p, "f(0)", &());
            let (w, st2) = eval_with(&p, "a", &());
            (v, st.error, w, st2.error)
        })
        .unwrap()
        .join()
        .unwrap();
    assert_eq!(out.0, 0.0);
    assert_eq!(
        out.1.unwrap().message,
        "recursion deeper than 400 calls (in \"f\")"
    );
    assert_eq!(out.2, 0.0);
    assert!(out
        .3
        .unwrap()
        .message
        .starts_with("recursion deeper than 400 calls"));
}

#[test]
fn functions_passed_as_arguments() {
    let p = program(
        "dot(v1,v2) : v1(1)*v2(1) + v1(2)*v2(2) + v1(3)*v2(3);
         D(i) = select(i, Dx, Dy, Dz); N(i) = select(i, Nx, Ny, Nz);
         apply(f, x) = f(x); twice(f, x) = apply(f, apply(f, x)); sq(x) = x*x;",
    );
    let mut host = RayValues::new(&[]);
    host.set(RayVar::Dx, 1.0)
        .set(RayVar::Dy, 2.0)
        .set(RayVar::Dz, 3.0);
    host.set(RayVar::Nx, 4.0)
        .set(RayVar::Ny, 5.0)
        .set(RayVar::Nz, 6.0);
    assert_eq!(eval_with(&p, "dot(D, N)", &host).0, 32.0);
    assert_eq!(eval_with(&p, "twice(sq, 3)", &()).0, 81.0);
    assert_eq!(eval_with(&p, "apply(sqrt, 16)", &()).0, 4.0);
    let (v, st) = eval_with(&p, "apply(2, 16)", &());
    assert_eq!(v, 0.0);
    assert_eq!(
        st.error.unwrap().message,
        "argument 1 of \"apply\" is not a function"
    );
}

#[test]
fn variables_are_computed_once_per_ray() {
    let p = program("r = Px * 2;");
    let c = p.compile(&[("r", "root")]).unwrap();
    let mut st = State::new(&c);
    let mut host = RayValues::new(&[]);
    host.set(RayVar::Px, 1.0);
    assert_eq!(c.eval(0, &mut st, &host), 2.0);
    host.set(RayVar::Px, 5.0);
    assert_eq!(
        c.eval(0, &mut st, &host),
        2.0,
        "the same ray: the value is kept"
    );
    st.next_ray();
    assert_eq!(c.eval(0, &mut st, &host), 10.0);
}

#[test]
fn constants_fold_and_the_last_definition_wins() {
    let p = program("PI : 3.14159265358979323846; DEGREE : PI/180; a : 2; a = 3; half(x) : x/2;");
    let c = p
        .compile(&[("DEGREE", "r"), ("a", "r"), ("half(4) + sqrt(4)", "r")])
        .unwrap();
    assert_eq!(c.roots[0], compile::Node::Num(std::f64::consts::PI / 180.0));
    assert_eq!(c.roots[1], compile::Node::Num(3.0));
    assert!(
        matches!(c.roots[2], compile::Node::Bin(..)),
        "a defined function is not folded"
    );
    assert_eq!(c.eval(2, &mut State::new(&c), &()), 4.0);
    assert!(c.vars.len() <= 3, "only what the roots reach is compiled");
}

#[test]
fn arg_reads_the_primitives_real_arguments() {
    let p = program("A1 = arg(1); AC = arg(0);");
    let host = RayValues::new(&[2.5, 7.0]);
    assert_eq!(eval_with(&p, "A1 + AC", &host).0, 4.5);
    let (_, st) = eval_with(&p, "arg(3)", &host);
    assert_eq!(
        st.error.unwrap().message,
        "arg(3): the primitive has 2 real arguments"
    );
}

#[test]
fn compile_errors_say_where_and_what() {
    let p = program("sq(x) : x*x;\nv = 1;\nbad = nothere + 1;\nloop1 = loop2; loop2 = loop1 * 2;");
    assert_eq!(
        compile_error(&p, "sq(1, 2)"),
        "root:1:1: \"sq\" takes 1 argument, called with 2"
    );
    assert_eq!(
        compile_error(&p, "atan2(1)"),
        "root:1:1: \"atan2\" takes 2 arguments, called with 1"
    );
    assert_eq!(
        compile_error(&p, "1 + nofunc(2)"),
        "root:1:5: undefined function \"nofunc\""
    );
    assert_eq!(
        compile_error(&p, "bad"),
        "t.cal:3:7: undefined variable \"nothere\""
    );
    assert_eq!(
        compile_error(&p, "sq + 1"),
        "root:1:1: \"sq\" is a function, used as a variable"
    );
    assert_eq!(
        compile_error(&p, "v(2)"),
        "root:1:1: \"v\" is a variable, called as a function"
    );
    assert_eq!(
        compile_error(&p, "Dx(2)"),
        "root:1:1: \"Dx\" is a variable, called as a function"
    );
    assert_eq!(
        compile_error(&p, "loop1"),
        "t.cal:4:24: \"loop1\" is defined in terms of itself"
    );
    assert_eq!(
        compile_error(&p, "sqrt(-1)"),
        "root:1:1: bad constant expression (domain error)"
    );
    assert_eq!(
        compile_error(&p, "2 * (1/0)"),
        "root:1:7: bad constant expression (division by zero)"
    );
}

#[test]
fn radiances_rayinit_loads_and_its_helpers_agree() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let lib = bin.parent().unwrap().join("lib/rayinit.cal");
    let text = std::fs::read_to_string(&lib).unwrap();
    let mut p = Program::new();
    p.load(&text, "rayinit.cal").unwrap();
    let mut host = RayValues::new(&[]);
    host.set(RayVar::Dx, 0.6)
        .set(RayVar::Dy, 0.8)
        .set(RayVar::Nz, 1.0)
        .set(RayVar::Nx, 0.5);
    let cases: &[(&str, f64)] = &[
        ("abs(-3) + sgn(-2) + sq(3)", 3.0 - 1.0 + 9.0),
        ("bound(0, 1.7, 1) + clip(-1) + frac(2.25)", 1.25),
        ("mod(7, 3) + tri(3.5, 1)", 1.0 + 0.5),
        ("dot(D, N)", 0.3),
        ("cross(3, D, N)", -0.4),
        ("and(1, 2) + or(-1, 3) + not(1)", 2.0 + 3.0 - 1.0),
        ("linterp(0.25, 2, 6) + Acos(2) + Sqrt(-1) + Exp(-200)", 3.0),
        ("DEGREE * 180", std::f64::consts::PI),
    ];
    for (e, want) in cases {
        let (v, st) = eval_with(&p, e, &host);
        assert!((v - want).abs() < 1e-12, "{e} = {v}, not {want}");
        assert!(st.error.is_none(), "{e}: {:?}", st.error);
    }
}

#[test]
fn the_renderer_calls_a_defined_function_with_numbers() {
    let p = program("sq(x) : x*x; hyp(a, b) = sqrt(sq(a) + sq(b));");
    let c = p.compile(&[("hyp(1, 1)", "root")]).unwrap();
    let slot = c.func("hyp").expect("reached from the root");
    assert_eq!(c.func("nothere"), None);
    let mut st = State::new(&c);
    assert_eq!(c.call(slot, &[3.0, 4.0], &mut st, &()), 5.0);
    assert_eq!(c.call(slot, &[3.0], &mut st, &()), 0.0);
    assert_eq!(
        st.error.unwrap().message,
        "\"hyp\" needs 2 arguments, given 1"
    );
}
