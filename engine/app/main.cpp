namespace thicket {
int appMain(int argc, char** argv);
}
int main(int argc, char** argv) { return thicket::appMain(argc, argv); }
