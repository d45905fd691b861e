//! Quickstart: prints the library version.
fn main() {
    println!("mvfit {}", mvfit::version_string());
}
