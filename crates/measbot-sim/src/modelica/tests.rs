//! Tests of the Modelica syntax layer: round trips of hand-written files in several styles,
//! the canonical layout, lookups, syntax errors with their positions, precedence, evaluation,
//! limits, and properties (no panic on any input; what parses prints back to the same tree).

use super::*;
use proptest::prelude::*;

const OMEDIT: &str = include_str!("testdata/omedit_motor_step.mo");
const PACKAGE: &str = include_str!("testdata/package_robot.mo");
const CUSTOM: &str = include_str!("testdata/measbot_custom.mo");
const LIBRARY: &str = include_str!("testdata/library_style.mo");
const FILES: [&str; 4] = [OMEDIT, PACKAGE, CUSTOM, LIBRARY];

fn ok(src: &str) -> StoredDefinition {
    parse(src).unwrap_or_else(|e| panic!("{e}\n{src}"))
}

fn err(src: &str) -> String {
    match parse(src) {
        Ok(_) => panic!("parsed although invalid:\n{src}"),
        Err(e) => e.to_string(),
    }
}

fn expr(src: &str) -> Expr {
    parse_expression(src).unwrap_or_else(|e| panic!("{e}: {src}"))
}

fn no_env(_: &str) -> Option<f64> {
    None
}

fn num(x: &str) -> Expr {
    Expr::Number(Number {
        text: x.to_string(),
        value: x.parse().unwrap(),
    })
}

fn r(x: &str) -> Expr {
    Expr::reference(x)
}

fn bin(op: BinaryOp, a: Expr, b: Expr) -> Expr {
    Expr::Binary(op, Box::new(a), Box::new(b))
}

fn neg(a: Expr) -> Expr {
    Expr::Unary(UnaryOp::Neg, Box::new(a))
}

// ------------------------------------------------------------------ round trips and layout

#[test]
fn every_test_file_prints_back_to_the_same_tree() {
    for src in FILES {
        let tree = ok(src);
        let text = print(&tree);
        let again = parse(&text).unwrap_or_else(|e| panic!("printed text does not parse: {e}\n{text}"));
        assert_eq!(again, tree, "{text}");
        assert_eq!(print(&again), text, "printing is not idempotent");
    }
}

#[test]
fn canonical_layout_is_omedit_like() {
    let messy = "within Measbot;\nmodel   RobotCurrentStep \"Current step\"\n  parameter Real Rhalf=0.815;  \
        Modelica.Electrical.Analog.Basic.Resistor r(R=2*Rhalf) annotation(Placement(transformation(extent={{-10,-10},{10,10}},rotation=90)));\n\
        Real a,b;\nequation\n  connect(r.p,r.n) annotation(Line(points={{-10,0},{10,0}},color={0,0,255}));\n  a=-b^2;\n\
        der(b)=if a>0 then 1 else -1;\nannotation(experiment(StartTime=0,StopTime=10,Tolerance=1e-06,Interval=0.001));\nend RobotCurrentStep;";
    let expected = r#"within Measbot;
model RobotCurrentStep "Current step"
  parameter Real Rhalf = 0.815;
  Modelica.Electrical.Analog.Basic.Resistor r(R = 2*Rhalf) annotation(
    Placement(transformation(extent = {{-10, -10}, {10, 10}}, rotation = 90)));
  Real a, b;
equation
  connect(r.p, r.n) annotation(
    Line(points = {{-10, 0}, {10, 0}}, color = {0, 0, 255}));
  a = -b^2;
  der(b) = if a > 0 then 1 else -1;
  annotation(
    experiment(StartTime = 0, StopTime = 10, Tolerance = 1e-06, Interval = 0.001));
end RobotCurrentStep;
"#;
    assert_eq!(print(&ok(messy)), expected);
    assert_eq!(print(&ok(expected)), expected);
}

#[test]
fn nested_classes_sections_and_short_classes_layout() {
    let src = "package P\n  type V = Real(unit = \"V\") \"voltage\";\n\n  model A\n    V v;\n  protected\n    Real x;\n  initial equation\n    x = 0;\n  \
               equation\n    der(x) = v;\n  end A;\n\n  function f\n    input Real u;\n    output Real y;\n  algorithm\n    y := 2*u;\n  end f;\nend P;\n";
    assert_eq!(print(&ok(src)), src);
}

#[test]
fn numbers_and_strings_keep_their_text() {
    let src = "model M\n  parameter Real a = 1E3;\n  parameter Real b = 2.5e-5;\n  parameter Real c = .5;\n  parameter Real d = 1.;\n  \
               parameter String s = \"quote \\\" and\nnewline\";\nend M;\n";
    let printed = print(&ok(src));
    assert!(
        printed.contains("a = 1E3;") && printed.contains("b = 2.5e-5;") && printed.contains("d = 1.;"),
        "{printed}"
    );
    assert!(printed.contains("c = 0.5;"), ".5 is written with its leading zero: {printed}");
    assert!(printed.contains("\"quote \\\" and\nnewline\""), "{printed}");
    let m = ok(src);
    let s = m.find_class("M").unwrap().component("s").unwrap();
    let Some(Expr::String(lit)) = s.binding() else { panic!() };
    assert_eq!(lit.value(), "quote \" and\nnewline");
}

#[test]
fn unknown_annotations_survive_a_round_trip() {
    let src = "model M\n  Real x annotation(__Vendor_x(a = {1, 2}, b = \"s\", c(d = true)), Dialog(group = \"G\", enable = not y));\n  \
               annotation(\n    Icon(graphics = {Rectangle(extent = {{-100, 100}, {100, -100}}, fillPattern = FillPattern.Solid), Text(textString = \"%name\")}),\n    \
               Documentation(info = \"<html><p>x</p></html>\"),\n    __Vendor_y);\nend M;\n";
    let tree = ok(src);
    let printed = print(&tree);
    assert_eq!(ok(&printed), tree);
    assert!(printed.contains("__Vendor_x(a = {1, 2}, b = \"s\", c(d = true))"), "{printed}");
    assert!(printed.contains("Text(textString = \"%name\")"), "{printed}");
    assert!(printed.contains("    __Vendor_y);"), "{printed}");
}

/// The tree without its comments (in classes, sections and between classes).
fn without_comments(mut def: StoredDefinition) -> StoredDefinition {
    fn class(c: &mut ClassDef) {
        if let ClassBody::Long(sections) = &mut c.body {
            for s in sections.iter_mut() {
                match s {
                    Section::Public(els) | Section::Protected(els) => {
                        els.retain(|e| !matches!(e, Element::Comment(_)));
                        for e in els.iter_mut() {
                            if let Element::Class(c) = e {
                                class(c);
                            }
                        }
                    }
                    Section::Equations { equations, .. } => equations.retain(|e| !matches!(e.kind, EquationKind::Comment(_))),
                    Section::Algorithm { statements, .. } => statements.retain(|x| !matches!(x.kind, StatementKind::Comment(_))),
                }
            }
            // a section left empty by its comments was a section the file did not have
            sections.retain(|s| !matches!(s, Section::Public(els) if els.is_empty()));
        }
    }
    def.comments.clear();
    def.classes.iter_mut().for_each(class);
    def
}

#[test]
fn comments_anywhere_are_read_and_kept() {
    // Rebuild each file with a comment or a line break between every two tokens: the same
    // tree besides the comments, every comment printed again, and print → parse a fixed point.
    for src in FILES {
        let (tokens, lex_err) = super::lexer::tokenize(src);
        assert!(lex_err.is_none());
        let mut with_comments = String::new();
        for (i, t) in tokens.iter().enumerate() {
            with_comments.push_str(t.text);
            with_comments.push_str(match i % 3 {
                0 => " /* c */ ",
                1 => " // line comment\n",
                _ => "\n",
            });
        }
        let tree = ok(&with_comments);
        assert_eq!(without_comments(tree.clone()), without_comments(ok(src)));
        let printed = print(&tree);
        let count = |t: &str, c: &str| t.matches(c).count();
        assert_eq!(count(&printed, "/* c */"), count(&with_comments, "/* c */"));
        assert_eq!(count(&printed, "// line comment"), count(&with_comments, "// line comment"));
        assert_eq!(ok(&printed), tree);
    }
}

#[test]
fn old_style_class_annotations_are_merged_and_moved_last() {
    let src = "model M\n  annotation(Icon());\n  Real x;\nequation\n  x = 1;\n  annotation(experiment(StopTime = 3));\nend M;";
    let tree = ok(src);
    let m = tree.find_class("M").unwrap();
    assert_eq!(m.annotation.as_ref().unwrap().args.len(), 2);
    assert_eq!(m.experiment().unwrap().unwrap().stop_time, Some(3.0));
    assert_eq!(ok(&print(&tree)), tree);
}

#[test]
fn explicit_and_empty_sections_round_trip() {
    for src in [
        "model M\npublic\nend M;",
        "model M\npublic\n  Real x;\npublic\n  Real y;\nend M;",
        "model M\nprotected\nequation\nalgorithm\nend M;",
        "model M\nend M;",
        "final model M = N;",
    ] {
        let tree = ok(src);
        assert_eq!(ok(&print(&tree)), tree, "{src}");
    }
}

// ------------------------------------------------------------------ lookups

#[test]
fn omedit_file_components_connections_experiment() {
    let tree = ok(OMEDIT);
    assert_eq!(tree.within, None);
    let (path, m) = tree.last_model().unwrap();
    assert_eq!(path, "MotorStep");
    let comps = m.components();
    let names: Vec<&str> = comps.iter().map(|c| c.name()).collect();
    assert_eq!(names, ["resistor", "inductor", "emf", "ground", "stepVoltage", "inertia"]);
    let inertia = m.component("inertia").unwrap();
    assert_eq!(inertia.type_path().to_string(), "Modelica.Mechanics.Rotational.Components.Inertia");
    assert_eq!(eval(inertia.modifier("J").unwrap(), &no_env), Ok(2.5e-5));
    let phi = inertia.modification().unwrap().get("phi").unwrap();
    assert_eq!(
        phi.modification.as_ref().unwrap().get("fixed").unwrap().value,
        Some(Expr::Bool(true))
    );
    let placement = inertia.annotation().unwrap();
    assert_eq!(
        placement.value(&["Placement", "transformation", "origin"]).unwrap().to_points(),
        None
    );
    assert_eq!(
        placement.value(&["Placement", "transformation", "extent"]).unwrap().to_points(),
        Some(vec![[-10.0, -10.0], [10.0, 10.0]])
    );
    let rot = placement.value(&["Placement", "transformation", "rotation"]).unwrap();
    assert_eq!(eval(rot, &no_env), Ok(0.0));
    let sv = m.component("stepVoltage").unwrap();
    assert_eq!(
        eval(
            sv.annotation()
                .unwrap()
                .value(&["Placement", "transformation", "rotation"])
                .unwrap(),
            &no_env
        ),
        Ok(-90.0)
    );

    let conns = m.connections();
    assert_eq!(conns.len(), 6);
    assert_eq!(conns[0].a.as_name().as_deref(), Some("stepVoltage.p"));
    assert_eq!(conns[0].b.as_name().as_deref(), Some("resistor.p"));
    assert_eq!(conns[0].line_points(), Some(vec![[-60.0, 20.0], [-60.0, 40.0], [-40.0, 40.0]]));
    assert_eq!(conns[5].line_points(), Some(vec![[50.0, 10.0], [70.0, 10.0]]));
    let color = conns[2].annotation().unwrap().value(&["Line", "color"]).unwrap();
    assert_eq!(color, &Expr::Array(vec![num("0"), num("0"), num("255")]));

    let exp = m.experiment().unwrap().unwrap();
    assert_eq!(
        exp,
        Experiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            interval: Some(0.001)
        }
    );
    let uses = m.annotation.as_ref().unwrap().find(&["uses", "Modelica", "version"]).unwrap();
    assert_eq!(uses.value, Some(Expr::string("4.0.0")));
    assert!(m.parameters().is_empty());
}

#[test]
fn package_lookups_and_parameter_values() {
    let tree = ok(PACKAGE);
    assert_eq!(tree.within, Some(Path::default()));
    let paths: Vec<String> = tree.all_classes().into_iter().map(|(p, _)| p).collect();
    assert_eq!(paths, ["Robot", "Robot.Motor", "Robot.System"]);
    assert_eq!(tree.last_model().unwrap().0, "Robot.System");
    assert!(tree.find_class("Robot.Nothing").is_none() && tree.find_class("Motor").is_none());

    let pkg = tree.find_class("Robot").unwrap();
    let imports: Vec<&ImportKind> = pkg.imports().map(|i| &i.kind).collect();
    assert_eq!(
        imports[0],
        &ImportKind::Renamed {
            alias: "SI".into(),
            path: Path::new("Modelica.Units.SI")
        }
    );
    assert_eq!(imports[1], &ImportKind::Qualified(Path::new("Modelica.Constants.pi")));
    assert_eq!(imports[2], &ImportKind::Unqualified(Path::new("Modelica.Mechanics.Rotational")));
    assert_eq!(
        imports[3],
        &ImportKind::Multiple {
            package: Path::new("Modelica.Electrical.Analog"),
            names: vec!["Basic".into(), "Sources".into()]
        }
    );

    let motor = tree.find_class("Robot.Motor").unwrap();
    assert_eq!(motor.description.as_ref().unwrap().value(), "DC motor M 586 0585");
    let params: Vec<&str> = motor.parameters().iter().map(|c| c.name()).collect();
    assert_eq!(params, ["Rhalf", "R", "L", "k", "J"]);
    assert_eq!(motor.component("R").unwrap().description().as_deref(), Some("Armature resistance"));
    assert_eq!(motor.component("J").unwrap().description().as_deref(), Some("Rotor inertia"));
    assert!(motor.component("resistor").unwrap().protected && !motor.component("p").unwrap().protected);
    let resistor = motor.component("resistor").unwrap();
    assert!(resistor.modification().unwrap().args[0].final_);
    let values = motor.parameter_values();
    assert_eq!(values["R"], Ok(2.0 * 0.815));
    assert_eq!(values["k"], Ok(0.0533));
    assert_eq!(motor.connections().len(), 6);
    assert_eq!(motor.connections()[2].b.as_name().as_deref(), Some("emf.p"));

    let system = tree.find_class("Robot.System").unwrap();
    assert_eq!(system.parameter_values()["Vstep"], Ok(10.0));
    assert_eq!(system.experiment().unwrap().unwrap().stop_time, Some(2.0));
    assert_eq!(system.experiment().unwrap().unwrap().start_time, None);
    assert_eq!(
        eval(system.component("source").unwrap().modifier("startTime").unwrap(), &no_env),
        Ok(0.5)
    );
    assert_eq!(system.component("motor").unwrap().modifier("Rhalf"), Some(&num("0.8")));
    assert_eq!(
        system.component("angleDegrees").unwrap().binding().map(print_expr).as_deref(),
        Some("load.phi*180/pi")
    );
    assert_eq!(pkg.experiment(), Ok(None));
}

#[test]
fn within_prefix_finds_classes_and_editing_through_find_class_mut() {
    let mut tree = ok(CUSTOM);
    assert_eq!(tree.within, Some(Path::new("Measbot")));
    assert!(tree.find_class("Measbot.Custom.NonlinearInductor").is_some());
    assert!(tree.find_class("Custom.NonlinearInductor").is_some());
    assert_eq!(tree.last_model().unwrap().0, "Measbot.Custom.Uses");
    let ind = tree.find_class("Measbot.Custom.NonlinearInductor").unwrap();
    assert_eq!(
        ind.extends().next().unwrap().base.to_string(),
        "Modelica.Electrical.Analog.Interfaces.OnePort"
    );
    let eqs: Vec<&Equation> = ind.equations().collect();
    assert_eq!(eqs.len(), 4);
    let call = |f: &str, args: Vec<Expr>| {
        Expr::Call(Call {
            func: Path::new(f),
            args,
            named: vec![],
        })
    };
    assert_eq!(
        eqs[1].kind,
        EquationKind::Eq {
            lhs: r("v"),
            rhs: bin(BinaryOp::Mul, call("L", vec![r("i")]), call("der", vec![r("i")]))
        }
    );
    assert_eq!(
        eqs[2].kind,
        EquationKind::Eq {
            lhs: r("phi"),
            rhs: bin(BinaryOp::Mul, r("k1"), call("atan", vec![bin(BinaryOp::Mul, r("k2"), r("i"))]))
        }
    );
    assert!(matches!(&eqs[3].kind, EquationKind::Call(c) if c.func.to_string() == "assert" && c.args.len() == 2));
    assert_eq!(ind.parameter_values()["k2"], Ok(3.0));

    let m = tree.find_class_mut("Measbot.Custom.NonlinearInductor").unwrap();
    m.description = Some(StringLit::new("edited \"here\""));
    let printed = print(&tree);
    assert!(printed.contains("model NonlinearInductor \"edited \\\"here\\\"\""), "{printed}");
    assert_eq!(ok(&printed), tree);
}

#[test]
fn custom_file_constructs() {
    let tree = ok(CUSTOM);
    let custom = tree.find_class("Custom").unwrap();
    let mode = custom.classes().find(|c| c.name == "Mode").unwrap();
    let ClassBody::Enumeration(lits) = &mode.body else { panic!() };
    assert_eq!(
        lits.iter().map(|l| l.name.as_str()).collect::<Vec<_>>(),
        ["Current", "Voltage", "Free"]
    );
    let pin = custom.classes().find(|c| c.name == "Pin").unwrap();
    assert_eq!(pin.component("i").unwrap().clause.flow, FlowPrefix::Flow);
    let base = tree.find_class("Custom.Base").unwrap();
    assert!(base.prefixes.partial);
    assert_eq!(base.components().iter().filter(|c| c.type_path().to_string() == "Pin").count(), 2);
    let uses = tree.find_class("Custom.Uses").unwrap();
    let y = uses.component("y").unwrap();
    assert_eq!(y.clause.causality, Causality::Output);
    // -2^2 + (-2)^2 - 2^(-1) + (a - (b - c)) / (d*e)
    let env = |n: &str| match n {
        "a" => Some(1.0),
        "b" => Some(2.0),
        "c" => Some(4.0),
        "d" => Some(0.5),
        "e" => Some(6.0),
        _ => None,
    };
    assert_eq!(eval(y.binding().unwrap(), &env), Ok(-4.0 + 4.0 - 0.5 + (1.0 - (2.0 - 4.0)) / 3.0));
    let saturate = tree.find_class("Custom.saturate").unwrap();
    let ClassBody::Long(sections) = &saturate.body else { panic!() };
    let Some(Section::Algorithm { statements, .. }) = sections.last() else {
        panic!()
    };
    assert_eq!(statements.len(), 3);
    assert!(matches!(&statements[1].kind, StatementKind::If { branches, otherwise } if branches.len() == 2 && otherwise.is_empty()));
    assert_eq!(
        uses.parameter_values()["sel"],
        Err(EvalError::NotNumeric { expr: "m[end, 1]".into() })
    );
}

#[test]
fn library_style_file() {
    let tree = ok(LIBRARY);
    assert_eq!(tree.within, Some(Path::new("Measbot.Library.Electrical")));
    let m = tree.find_class("Measbot.Library.Electrical.HeatedResistor").unwrap();
    let bases: Vec<String> = m.extends().map(|x| x.base.to_string()).collect();
    assert_eq!(
        bases,
        [
            "Modelica.Electrical.Analog.Interfaces.OnePort",
            "Modelica.Electrical.Analog.Interfaces.ConditionalHeatPort"
        ]
    );
    let heat = m.extends().nth(1).unwrap().modification.as_ref().unwrap();
    assert!(heat.get("useHeatPort").unwrap().final_);
    assert_eq!(
        m.parameter_values()["R"],
        Ok(1.0),
        "a parameter without binding takes its start value"
    );
    assert_eq!(m.parameter_values()["eps"], Ok(1e-15));
    let port = m.component("port").unwrap().modification().unwrap().get("T").unwrap();
    assert_eq!(port.value, Some(r("T_heatPort")));
    assert_eq!(port.modification.as_ref().unwrap().get("start").unwrap().value, Some(r("T_ref")));
    let power = m.component("power").unwrap();
    let icon = power
        .annotation()
        .unwrap()
        .value(&["Placement", "iconTransformation", "rotation"])
        .unwrap();
    assert_eq!(eval(icon, &no_env), Ok(270.0));
    let info = m.annotation.as_ref().unwrap().value(&["Documentation", "info"]).unwrap();
    let Expr::String(info) = info else { panic!() };
    assert!(info.value().contains("it may be \"negative\".</p>\n</html>"), "{}", info.value());
    let Some(Expr::Array(graphics)) = m.annotation.as_ref().unwrap().value(&["Icon", "graphics"]) else {
        panic!()
    };
    assert_eq!(graphics.len(), 4);
    assert!(
        matches!(&graphics[3], Expr::Call(c) if c.func.to_string() == "Line" && c.named[0] == ("visible".to_string(), r("useHeatPort")))
    );
}

#[test]
fn crlf_tabs_and_byte_order_mark_read_like_the_original() {
    for src in FILES {
        let dos = format!("\u{FEFF}{}", src.replace("  ", "\t").replace('\n', "\r\n"));
        let (a, b) = (ok(&dos), ok(src));
        // Strings that span lines keep their own line ends: compare everything but strings.
        assert_eq!(print(&a).replace('\r', ""), print(&b));
    }
}

// ------------------------------------------------------------------ syntax errors

#[test]
fn syntax_errors_name_line_column_expected_and_found() {
    let cases: &[(&str, &str)] = &[
        (
            "model M\n  parameter Real J = 1\n  Real x;\nend M;",
            "line 3, column 3: expected ';' after the declaration of 'J', found 'Real'",
        ),
        ("package P\n  model A\n  end B;\nend P;", "line 3, column 7: expected 'A' after 'end' (closing the class opened at line 2), found 'B'"),
        ("model M\n  Real x;\n", "line 3, column 1: expected 'end M;' closing the class opened at line 1, found end of file"),
        (
            "model M\n  Real x(start = 1;\nend M;",
            "line 2, column 19: expected ',' or ')' after the modification of 'start' (opened at line 2, column 9), found ';'",
        ),
        ("model M\n  Real x;\nequation\n  x = 2^3^2;\nend M;", "line 4, column 10: expected an operator other than a second '^' ('^' is not associative: write '(a^b)^c' or 'a^(b^c)'), found '^'"),
        ("model M\nequation\n  x = a < b < c;\nend M;", "line 3, column 13: expected an operator other than a comparison (comparisons cannot be chained: use 'and'), found '<'"),
        ("model M\nequation\n  x = a*-b;\nend M;", "line 3, column 9: expected an operand (a sign after an operator needs parentheses: 'a*(-b)', '2^(-1)'), found '-'"),
        ("model M\nequation\n  x := 1;\nend M;", "line 3, column 5: expected '=' in the equation (':=' assigns in algorithm sections only), found ':='"),
        ("function f\nalgorithm\n  y = 1;\nend f;", "line 3, column 5: expected ':=' after 'y' (algorithm sections assign with ':='), found '='"),
        ("model M\n  Real x\nequation\nend M;", "line 3, column 1: expected ';' after the declaration of 'x', found 'equation'"),
        ("model M\n  Real end;\nend M;", "line 2, column 8: expected a component name after type 'Real' ('end' is a reserved word), found 'end'"),
        ("model M\n  x = 1;\nend M;", "line 2, column 5: expected a component name after type 'x', found '='"),
        ("model M\n  Real x;\n  = 1;\nend M;", "line 3, column 3: expected a declaration, a section ('equation', 'protected', …) or 'end M;' (equations go after 'equation'), found '='"),
        ("model M\nend M", "line 2, column 6: expected ';' after the definition of class 'M', found end of file"),
        ("", "line 1, column 1: expected a class definition ('model', 'package', …), found end of file"),
        ("model M end M; within P;", "line 1, column 16: expected another class definition or the end of the file ('within' must come first), found 'within'"),
        ("model M\n  String s = \"never closed;\nend M;", "line 3, column 7: expected '\"' closing the string started at line 2, column 14, found end of file"),
        ("model M\n  Real x = f(a = 1, 2);\nend M;", "line 2, column 21: expected a named argument 'name = value' in the call of 'f' (positional arguments come first), found '2'"),
        ("model M\n  Real x = {1, 2;\nend M;", "line 2, column 17: expected ',' or '}' in the array opened at line 2, column 12, found ';'"),
        ("model M\nequation\n  connect(a.p b.n);\nend M;", "line 3, column 15: expected ',' between the two connectors of 'connect', found 'b'"),
        ("model M\nequation\n  if x then\n    y = 1;\n  end when;\nend M;", "line 5, column 7: expected 'if' after 'end' closing the if block, found 'when'"),
        ("model M\n  Real x = if a then 1;\nend M;", "line 2, column 23: expected 'else' or 'elseif' in the if-expression (an if-expression needs an else branch), found ';'"),
        ("model M\n  Real x = (1 + 2;\nend M;", "line 2, column 18: expected ')' closing the '(' at line 2, column 12, found ';'"),
        ("expandable model M\nend M;", "line 1, column 12: expected 'connector' after 'expandable', found 'model'"),
    ];
    for (src, expected) in cases {
        assert_eq!(&err(src), expected, "for:\n{src}");
    }
}

#[test]
fn refusals_say_what_is_not_supported() {
    let cases: &[(&str, &str)] = &[
        ("model M\n  redeclare Real x;\nend M;", "'redeclare' is not supported"),
        (
            "model M\n  A a(redeclare B b);\nend M;",
            "'redeclare' in modifications is not supported",
        ),
        (
            "model M\n  replaceable A a constrainedby B;\nend M;",
            "'constrainedby' is not supported",
        ),
        ("model M\n  Real x := 1;\nend M;", "':=' bindings are not supported"),
        ("function f\nexternal \"C\";\nend f;", "external functions are not supported"),
        ("model extends M\nend M;", "'class extends' definitions are not supported"),
        (
            "operator record R\nend R;",
            "'operator', 'pure' and 'impure' classes are not supported",
        ),
        ("type E = enumeration(:);", "'enumeration(:)' is not supported"),
        ("model M\n  .A a;\nend M;", "names starting with '.' are not supported"),
        (
            "model M\nequation\n  x = a .+ b;\nend M;",
            "element-wise operators are not supported",
        ),
        (
            "model M\nequation\n  x = a .* b;\nend M;",
            "element-wise operators are not supported",
        ),
        (
            "model M\n  Real x = sum(i for i in 1:3);\nend M;",
            "reductions 'f(e for i in r)' are not supported",
        ),
        (
            "model M\n  Real x[3] = {i for i in 1:3};\nend M;",
            "array comprehensions '{e for i in r}' are not supported",
        ),
        (
            "model M\n  Real x = (1, 2);\nend M;",
            "parenthesised lists '(a, b)' are not supported",
        ),
        (
            "function f\nalgorithm\n  (a, b) := g(1);\nend f;",
            "tuple assignments '(a, b) := f(…)' are not supported",
        ),
        ("type T = der(f, x);", "'der' class definitions are not supported"),
        (
            "model M\n  Real x = f(function g());\nend M;",
            "function partial application is not supported",
        ),
    ];
    for (src, needle) in cases {
        let e = err(src);
        assert!(e.contains(needle), "{src}\n→ {e}\n(expected it to mention {needle:?})");
        assert!(e.starts_with("line "), "{e}");
    }
}

// ------------------------------------------------------------------ expressions

#[test]
fn precedence_and_associativity() {
    assert_eq!(expr("-2^2"), neg(bin(BinaryOp::Pow, num("2"), num("2"))));
    assert_eq!(eval(&expr("-2^2"), &no_env), Ok(-4.0));
    assert_eq!(eval(&expr("(-2)^2"), &no_env), Ok(4.0));
    assert_eq!(expr("a - b - c"), bin(BinaryOp::Sub, bin(BinaryOp::Sub, r("a"), r("b")), r("c")));
    assert_eq!(expr("a / b * c"), bin(BinaryOp::Mul, bin(BinaryOp::Div, r("a"), r("b")), r("c")));
    assert_eq!(
        expr("-a*b + c"),
        bin(BinaryOp::Add, neg(bin(BinaryOp::Mul, r("a"), r("b"))), r("c"))
    );
    assert_eq!(
        expr("a or b and not c"),
        bin(
            BinaryOp::Or,
            r("a"),
            bin(BinaryOp::And, r("b"), Expr::Unary(UnaryOp::Not, Box::new(r("c"))))
        )
    );
    assert_eq!(
        expr("a + 1 < b * 2"),
        bin(
            BinaryOp::Lt,
            bin(BinaryOp::Add, r("a"), num("1")),
            bin(BinaryOp::Mul, r("b"), num("2"))
        )
    );
    assert_eq!(
        expr("if a then 1 elseif b then 2 else 3 + 4"),
        Expr::If {
            branches: vec![(r("a"), num("1")), (r("b"), num("2"))],
            otherwise: Box::new(bin(BinaryOp::Add, num("3"), num("4")))
        }
    );
    assert_eq!(
        expr("1:2:9"),
        Expr::Range {
            start: Box::new(num("1")),
            step: Some(Box::new(num("2"))),
            stop: Box::new(num("9"))
        }
    );
    for (src, v) in [
        ("1 + 2*3^2", 19.0),
        ("2^3*2", 16.0),
        ("2*3^2", 18.0),
        ("8/4/2", 1.0),
        ("10 - 4 - 3", 3.0),
        ("-3 - -(2)", f64::NAN),
    ] {
        if v.is_nan() {
            assert!(parse_expression(src).is_err(), "{src}");
        } else {
            assert_eq!(eval(&expr(src), &no_env), Ok(v), "{src}");
        }
    }
}

#[test]
fn printing_adds_only_needed_parentheses() {
    for (src, printed) in [
        ("(a - (b - c))", "a - (b - c)"),
        ("((a - b) - c)", "a - b - c"),
        ("a*(b*c)", "a*(b*c)"),
        ("(a*b)*c", "a*b*c"),
        ("-(a + b)", "-(a + b)"),
        ("(-a)*b", "(-a)*b"),
        ("-(a*b)", "-a*b"),
        ("a + (-b)", "a + (-b)"),
        ("(a^b)^c", "(a^b)^c"),
        ("a^(b^c)", "a^(b^c)"),
        ("2^(-1)", "2^(-1)"),
        ("-2^2", "-2^2"),
        ("(a < b) == c", "(a < b) == c"),
        ("not (a and b)", "not (a and b)"),
        ("(not a) and b", "not a and b"),
        ("(if a then b else c) + 1", "(if a then b else c) + 1"),
        ("if a then b else if c then d else e", "if a then b else if c then d else e"),
        ("x[end, :] * {1, 2}", "x[end, :]*{1, 2}"),
        ("f(1, x = 2)", "f(1, x = 2)"),
        ("[1, 2; 3, 4]", "[1, 2; 3, 4]"),
        ("(1:3):2", "(1:3):2"),
        ("Modelica.Constants.pi", "Modelica.Constants.pi"),
        ("\"a\" + \"b\"", "\"a\" + \"b\""),
    ] {
        let e = expr(src);
        assert_eq!(print_expr(&e), printed, "{src}");
        assert_eq!(expr(printed), e, "{printed}");
    }
}

#[test]
fn numbers_built_in_code_read_back_exactly() {
    for v in [2.5e-5, 1.0, 0.1, 1e-300, 1.7976931348623157e308, 123456.789, 3.0, -4.5, 0.0] {
        let e = Expr::number(v);
        let text = print_expr(&e);
        assert_eq!(eval(&expr(&text), &no_env), Ok(v), "{text}");
        assert_eq!(expr(&text), e);
    }
    assert_eq!(print_expr(&Expr::number(2.5e-5)), "0.000025");
    assert_eq!(print_expr(&Expr::number(2.5e-7)), "2.5e-7");
    assert_eq!(print_expr(&Expr::number(-3.0)), "-3");
    assert_eq!(print_expr(&Expr::integer(-7)), "-7");
    assert_eq!(print_expr(&Expr::number(f64::INFINITY)), "1/0");
}

#[test]
fn string_literals_escape_and_unescape() {
    let lit = StringLit::new("a \"b\" \\ c\nd");
    assert_eq!(lit.raw, "a \\\"b\\\" \\\\ c\nd");
    assert_eq!(lit.value(), "a \"b\" \\ c\nd");
    assert_eq!(StringLit { raw: "x\\ny\\t\\'".into() }.value(), "x\ny\t'");
}

// ------------------------------------------------------------------ evaluation

#[test]
fn eval_values_by_hand() {
    let env = |n: &str| match n {
        "Rhalf" => Some(0.815),
        "m" => Some(5.5),
        "r" => Some(0.02),
        _ => None,
    };
    let cases = [
        ("2*Rhalf", 1.63),
        ("0.5*m*r^2", 0.5 * 5.5 * 0.0004),
        ("Modelica.Constants.pi/4", std::f64::consts::FRAC_PI_4),
        ("2*Modelica.Constants.g_n", 19.6133),
        ("Modelica.Constants.e^2", std::f64::consts::E * std::f64::consts::E),
        ("sqrt(16) + abs(-3)", 7.0),
        ("exp(0) + log(1) + sin(0) + cos(0) + tan(0) + atan(0)", 2.0),
        ("Modelica.Math.atan2(1, 1)*4", std::f64::consts::PI),
        ("max(1, 2) - min(1, 2)", 1.0),
        ("+3 - (2 - 5)", 6.0),
        ("1e3*2.5e-5", 0.025),
        ("-(-(2))", 2.0),
    ];
    for (src, v) in cases {
        let got = eval(&expr(src), &env).unwrap_or_else(|e| panic!("{src}: {e}"));
        assert!((got - v).abs() <= 1e-12 * v.abs().max(1.0), "{src}: {got} ≠ {v}");
    }
}

#[test]
fn eval_errors_name_the_culprit() {
    let cases = [
        ("2*Rfull", "unknown reference 'Rfull' (not a parameter with a numeric value)"),
        (
            "foo(1)",
            "unknown function 'foo' (known: sqrt, sin, cos, tan, asin, acos, atan, atan2, exp, log, log10, abs, min, max)",
        ),
        (
            "Modelica.Math.sqrt(4)",
            "unknown function 'Modelica.Math.sqrt' (known: sqrt, sin, cos, tan, asin, acos, atan, atan2, exp, log, log10, abs, min, max)",
        ),
        ("1 + 1/(2 - 2)", "division by zero in '1/(2 - 2)'"),
        ("3 + sqrt(-1)", "'sqrt(-1)' has no finite value"),
        ("log(0)", "'log(0)' has no finite value"),
        ("10^400", "'10^400' has no finite value"),
        ("1e999", "'1e999' has no finite value"),
        ("\"abc\"", "'\"abc\"' is not a numeric constant expression"),
        ("a < 1", "'a < 1' is not a numeric constant expression"),
        ("x[1]", "'x[1]' is not a numeric constant expression"),
        ("sin(1, 2)", "'sin(1, 2)': takes one positional argument"),
        ("atan2(x = 1)", "'atan2(x = 1)': takes two positional arguments"),
    ];
    for (src, msg) in cases {
        assert_eq!(eval(&expr(src), &no_env).map_err(|e| e.to_string()), Err(msg.to_string()), "{src}");
    }
}

#[test]
fn parameter_values_follow_dependencies_and_report_cycles() {
    let src =
        "model M\n  parameter Real c = b + 1;\n  parameter Real b = 2*a;\n  parameter Real a = 3;\n  parameter Real s(start = 4);\n  \
               parameter Real p = q;\n  parameter Real q = p;\n  parameter Real u = unknown + a;\n  parameter Real w = u;\n  \
               parameter Boolean flag = true;\n  constant Real k = Modelica.Constants.pi;\n  Real notParam = 1;\nend M;";
    let tree = ok(src);
    let v = tree.find_class("M").unwrap().parameter_values();
    assert_eq!(v["a"], Ok(3.0));
    assert_eq!(v["b"], Ok(6.0));
    assert_eq!(v["c"], Ok(7.0));
    assert_eq!(v["s"], Ok(4.0));
    assert_eq!(v["k"], Ok(std::f64::consts::PI));
    assert_eq!(
        v["p"],
        Err(EvalError::Circular {
            names: vec!["p".into(), "q".into(), "p".into()]
        })
    );
    assert_eq!(
        v["q"],
        Err(EvalError::Circular {
            names: vec!["p".into(), "q".into(), "p".into()]
        })
    );
    assert_eq!(v["u"], Err(EvalError::UnknownReference { name: "unknown".into() }));
    assert_eq!(v["w"], Err(EvalError::UnknownReference { name: "unknown".into() }));
    assert_eq!(v["flag"], Err(EvalError::NotNumeric { expr: "true".into() }));
    assert!(!v.contains_key("notParam"));

    let chain: String = (0..200)
        .map(|i| {
            format!(
                "  parameter Real p{i} = {};\n",
                if i == 0 { "1".to_string() } else { format!("p{} + 1", i - 1) }
            )
        })
        .collect();
    let tree = ok(&format!("model C\n{chain}end C;"));
    let v = tree.find_class("C").unwrap().parameter_values();
    assert_eq!(v["p0"], Ok(1.0));
    assert!(
        v.values().all(|r| r.is_ok() || matches!(r, Err(EvalError::TooDeep { .. }))),
        "{v:?}"
    );
}

// ------------------------------------------------------------------ limits and speed

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let deep = format!("model M\n  Real x = {}1{};\nend M;", "(".repeat(100_000), ")".repeat(100_000));
    assert!(err(&deep).contains("at most 100 levels of nesting"));
    let deep_mod = format!("model M\n  A a{}{};\nend M;", "(b".repeat(5000), ")".repeat(5000));
    assert!(err(&deep_mod).contains("levels of nesting"));
    let deep_class = format!("{}{}", "package P\n".repeat(3000), "end P;\n".repeat(3000));
    assert!(err(&deep_class).contains("levels of nesting"));
    let long_sum = format!("model M\n  Real x = {};\nend M;", vec!["a"; 5000].join(" + "));
    assert!(err(&long_sum).contains("levels of nesting"));
    let fine_sum = format!("model M\n  Real x = {};\nend M;", vec!["a"; 60].join(" + "));
    ok(&fine_sum);
    let deep_if = format!(
        "model M\nequation\n{}{}end M;",
        "if c then\n".repeat(3000),
        "end if;\n".repeat(3000)
    );
    assert!(err(&deep_if).contains("levels of nesting"));
}

fn fifty_components() -> String {
    let mut src = String::from("within Measbot;\nmodel Big \"fifty components\"\n");
    for i in 0..50 {
        src.push_str(&format!(
            "  Modelica.Mechanics.Rotational.Components.Inertia inertia{i}(J = 2.5e-5*{i}, phi(start = 0, fixed = true)) \"inertia {i}\" annotation(\n    \
             Placement(visible = true, transformation(origin = {{{}, {}}}, extent = {{{{-10, -10}}, {{10, 10}}}}, rotation = 90)));\n",
            i * 20 - 500,
            i % 7 * 10
        ));
    }
    src.push_str("equation\n");
    for i in 0..49 {
        src.push_str(&format!(
            "  connect(inertia{i}.flange_b, inertia{}.flange_a) annotation(\n    Line(points = {{{{{}, 0}}, {{{}, 0}}}}, color = {{0, 0, 0}}));\n",
            i + 1,
            i * 20 - 490,
            i * 20 - 470
        ));
    }
    src.push_str("  annotation(\n    experiment(StartTime = 0, StopTime = 10, Tolerance = 1e-06, Interval = 0.001));\nend Big;\n");
    src
}

#[test]
fn fifty_component_file_round_trips() {
    // (its parse time is measured by the e2e test and the benchmarks, not asserted here)
    let src = fifty_components();
    let tree = ok(&src);
    assert_eq!(print(&tree), src);
    let big = tree.find_class("Measbot.Big").unwrap();
    assert_eq!(big.components().len(), 50);
    assert_eq!(big.connections().len(), 49);
    assert_eq!(eval(big.component("inertia4").unwrap().modifier("J").unwrap(), &no_env), Ok(1e-4));
}

// ------------------------------------------------------------------ properties

/// Snippets inserted by the mutation property: tokens that break structure in many ways.
const SNIPPETS: &[&str] = &[
    ";",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    ",",
    "=",
    ":=",
    ".",
    "^",
    "-",
    "end",
    "end M;",
    "model",
    "equation",
    "if",
    "then",
    "else",
    "for",
    "loop",
    "\"",
    "'",
    "/*",
    "*/",
    "//",
    "\n",
    "annotation(",
    "1e",
    ".5",
    "1.",
    "x.",
    "connect(",
    "der(",
    "not",
    "and",
    "each",
    "final",
    "within",
    "import",
    "extends",
    "\\",
    "é",
    "\u{0}",
    "$",
    "protected",
    "algorithm",
    ":",
    "initial",
    "when",
    "0",
    "function",
    "elseif",
];

fn mutate(src: &str, ops: &[(usize, u8, usize)]) -> String {
    let mut s: Vec<char> = src.chars().collect();
    for &(at, op, arg) in ops {
        let at = if s.is_empty() { 0 } else { at % (s.len() + 1) };
        match op % 3 {
            0 => {
                let end = (at + arg % 12).min(s.len());
                s.drain(at..end);
            }
            1 => {
                let snippet = SNIPPETS[arg % SNIPPETS.len()];
                for (k, c) in snippet.chars().enumerate() {
                    s.insert(at + k, c);
                }
            }
            _ => {
                if at < s.len() {
                    s[at] = SNIPPETS[arg % SNIPPETS.len()].chars().next().unwrap_or(' ');
                }
            }
        }
    }
    s.into_iter().collect()
}

/// What parses prints back to the same tree (and printing is then stable).
fn check_round_trip(src: &str) -> Result<(), TestCaseError> {
    if let Ok(tree) = parse(src) {
        let text = print(&tree);
        let again = parse(&text);
        prop_assert_eq!(again.as_ref(), Ok(&tree), "printed:\n{}", text);
        prop_assert_eq!(print(&tree), text);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, .. ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(src in "\\PC{0,200}") {
        let _ = parse(&src);
        let _ = parse_expression(&src);
        check_round_trip(&src)?;
    }

    #[test]
    fn arbitrary_modelica_like_text_never_panics(
        words in proptest::collection::vec(0usize..SNIPPETS.len() + 4, 0..60)
    ) {
        let extra = ["x", "M", "Real", " "];
        let src: String = words.iter().map(|&w| if w < SNIPPETS.len() { SNIPPETS[w] } else { extra[w - SNIPPETS.len()] }).collect::<Vec<_>>().join(" ");
        let src = format!("model M {src}");
        let _ = parse(&src);
        check_round_trip(&src)?;
    }

    #[test]
    fn mutated_files_never_panic_and_round_trip(
        file in 0usize..FILES.len(),
        ops in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..4)
    ) {
        let src = mutate(FILES[file], &ops);
        match parse(&src) {
            Ok(_) => check_round_trip(&src)?,
            Err(e) => {
                prop_assert!(e.line >= 1 && e.column >= 1);
                prop_assert!(!e.expected.is_empty() && !e.found.is_empty());
            }
        }
    }

    #[test]
    fn printed_numbers_read_back(v in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO) {
        let e = Expr::number(v);
        let back = eval(&parse_expression(&print_expr(&e)).unwrap(), &no_env).unwrap();
        prop_assert_eq!(back, if v == 0.0 { 0.0 } else { v });
    }
}
