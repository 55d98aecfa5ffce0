//! Composition: the statements of an included model, with every name it declares
//! prefixed (`y` becomes `lead_y`) except the names it shares with the including
//! model, the Newtonian frame `N` and the origin `O`.

use crate::ast::{IncludeDecl, Item, Target};
use std::collections::BTreeSet;
use syn::visit_mut::VisitMut;
use syn::{Expr, Ident};

/// The names a list of statements declares.
fn declared(items: &[Item]) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for item in items {
        match item {
            Item::Parameters(list) | Item::Coordinates(list) | Item::Speeds(list) => {
                out.extend(list.iter().map(|n| n.name.to_string()));
            }
            Item::Speed(n) => {
                out.insert(n.name.to_string());
            }
            Item::Frame { name, .. }
            | Item::Point { name, .. }
            | Item::Let { name, .. }
            | Item::Body { name, .. }
            | Item::Particle { name, .. } => {
                out.insert(name.to_string());
            }
            _ => {}
        }
    }
    out
}

/// Renames the declared, not shared names of an included model.
struct Renamer {
    prefix: String,
    local: BTreeSet<String>,
    /// `N` and `O` of the sub-model become these (attachment).
    mapped: Vec<(String, Ident)>,
}

impl Renamer {
    fn ident(&self, i: &mut Ident) {
        let name = i.to_string();
        if let Some((_, to)) = self.mapped.iter().find(|(from, _)| *from == name) {
            *i = Ident::new(&to.to_string(), i.span());
        } else if self.local.contains(&name) {
            *i = Ident::new(&format!("{}{}", self.prefix, i), i.span());
        }
    }

    fn expr(&mut self, e: &mut Expr) {
        self.visit_expr_mut(e);
    }
}

impl VisitMut for Renamer {
    fn visit_expr_path_mut(&mut self, p: &mut syn::ExprPath) {
        if p.qself.is_none() && p.path.segments.len() == 1 {
            let seg = &mut p.path.segments[0];
            if seg.arguments.is_none() {
                self.ident(&mut seg.ident);
            }
        }
    }

    fn visit_expr_call_mut(&mut self, c: &mut syn::ExprCall) {
        // Function names (`sin`, `vel`, `principal`) are not model names; arguments are.
        for a in c.args.iter_mut() {
            self.visit_expr_mut(a);
        }
    }

    fn visit_expr_method_call_mut(&mut self, m: &mut syn::ExprMethodCall) {
        self.visit_expr_mut(&mut m.receiver);
        for a in m.args.iter_mut() {
            self.visit_expr_mut(a);
        }
    }

    fn visit_expr_field_mut(&mut self, f: &mut syn::ExprField) {
        // `B.x`: rename the frame, never the axis.
        self.visit_expr_mut(&mut f.base);
    }
}

/// The included model's statements, renamed for `inc`. `shared` names stay as they
/// are; `N`, `O` and `t` are always shared.
pub fn rename(items: Vec<Item>, inc: &IncludeDecl) -> Vec<Item> {
    let mut mapped = Vec::new();
    if let Some((frame, point)) = &inc.attach {
        mapped.push(("N".to_string(), frame.clone()));
        if let Some(p) = point {
            mapped.push(("O".to_string(), p.clone()));
        }
    }
    let Some(alias) = &inc.alias else {
        // No prefix: the statements as they are (attached if asked), without the
        // including model's choices.
        let mut r = Renamer {
            prefix: String::new(),
            local: BTreeSet::new(),
            mapped,
        };
        let none = Ident::new("_", proc_macro2::Span::call_site());
        return items
            .into_iter()
            .filter_map(|item| rename_item(&mut r, item, &none, false))
            .collect();
    };
    let mut local = declared(&items);
    for s in &inc.shared {
        local.remove(&s.to_string());
    }
    for s in ["N", "O", "t"] {
        local.remove(s);
    }
    // The speed parameter is the including model's too.
    for item in &items {
        if let Item::Speed(n) = item {
            local.remove(&n.name.to_string());
        }
    }
    let mut r = Renamer {
        prefix: format!("{alias}_"),
        local,
        mapped,
    };
    items
        .into_iter()
        .filter_map(|item| rename_item(&mut r, item, alias, true))
        .collect()
}

fn rename_item(r: &mut Renamer, item: Item, alias: &Ident, label: bool) -> Option<Item> {
    Some(match item {
        Item::Parameters(mut list) => {
            list.iter_mut().for_each(|n| r.ident(&mut n.name));
            Item::Parameters(list)
        }
        Item::Coordinates(mut list) => {
            list.iter_mut().for_each(|n| r.ident(&mut n.name));
            Item::Coordinates(list)
        }
        Item::Speeds(mut list) => {
            list.iter_mut().for_each(|n| r.ident(&mut n.name));
            Item::Speeds(list)
        }
        Item::Frame { mut name, mut expr } => {
            r.ident(&mut name);
            // The first argument of `rotate` / `rotate_cs` is an axis, not a name.
            if let Expr::MethodCall(m) = &mut expr {
                r.expr(&mut m.receiver);
                for a in m.args.iter_mut().skip(1) {
                    r.expr(a);
                }
            } else {
                r.expr(&mut expr);
            }
            Item::Frame { name, expr }
        }
        Item::Point {
            mut name,
            mut on,
            mut expr,
        } => {
            r.ident(&mut name);
            if let Some(f) = on.as_mut() {
                r.ident(f);
            }
            r.expr(&mut expr);
            Item::Point { name, on, expr }
        }
        Item::Let { mut name, mut expr } => {
            r.ident(&mut name);
            r.expr(&mut expr);
            Item::Let { name, expr }
        }
        Item::Assign {
            mut target,
            span,
            mut expr,
        } => {
            match &mut target {
                Target::AngVel(i)
                | Target::Vel(i)
                | Target::Rate(i)
                | Target::Force(i)
                | Target::Torque(i) => r.ident(i),
            }
            r.expr(&mut expr);
            Item::Assign { target, span, expr }
        }
        Item::Body {
            mut name,
            mut fields,
        } => {
            r.ident(&mut name);
            fields.iter_mut().for_each(|(_, e)| r.expr(e));
            Item::Body { name, fields }
        }
        Item::Particle {
            mut name,
            mut fields,
        } => {
            r.ident(&mut name);
            fields.iter_mut().for_each(|(_, e)| r.expr(e));
            Item::Particle { name, fields }
        }
        Item::Constraint(mut c) => {
            if label {
                c.label = format!("{alias}: {}", c.label);
            }
            r.expr(&mut c.lhs);
            r.expr(&mut c.rhs);
            Item::Constraint(c)
        }
        Item::Independent(mut list) => {
            list.iter_mut().for_each(|i| r.ident(i));
            Item::Independent(list)
        }
        Item::Small(mut groups) => {
            for g in &mut groups {
                g.symbols.iter_mut().for_each(|i| r.ident(i));
            }
            Item::Small(groups)
        }
        Item::Operating(mut list) => {
            for (i, e) in &mut list {
                r.ident(i);
                r.expr(e);
            }
            Item::Operating(list)
        }
        // The including model decides what to emit and names the Newtonian frame.
        Item::Emit(_) | Item::Newtonian(_) => return None,
        other @ (Item::Speed(_) | Item::Time(_) | Item::Include(_)) => other,
    })
}
