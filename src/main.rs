fn main() {
    println!("capsize {}", capsize::VERSION);
}
