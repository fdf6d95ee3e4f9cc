//! The `snell` command line.

fn main() {
    println!("snell");
}
