<model name="m">
  <case name="c0">
    <case name="c1">
      <case name="c2">
        <case name="c3">
          <case name="c4">
            <case name="c5">
              <case name="c6">
                <case name="c7">
                  <case name="c8">
                    <case name="c9">
                      <case name="c10">
                        <case name="c11">
                          <case name="c12">
                            <case name="c13">
                              <case name="c14">
                                <case name="c15">
                                  <case name="c16">
                                    <case name="c17">
                                      <case name="c18">
                                        <case name="c19">
                                          <case name="c20">
                                            <case name="c21">
                                              <case name="c22">
                                                <case name="c23">
                                                  <case name="c24">
                                                    <case name="c25">
                                                      <case name="c26">
                                                        <case name="c27">
                                                          <case name="c28">
                                                            <case name="c29">
                                                              <case name="c30">
                                                                <case name="c31">
                                                                  <case name="c32">
                                                                    <case name="c33">
                                                                      <case name="c34">
                                                                        <case name="c35">
                                                                          <case name="c36">
                                                                            <case name="c37">
                                                                              <case name="c38">
                                                                                <case name="c39">
                                                                                  <case name="c40">
                                                                                    <case name="c41">
                                                                                      <case name="c42">
                                                                                        <case name="c43">
                                                                                          <case name="c44">
                                                                                            <case name="c45">
                                                                                              <case name="c46">
                                                                                                <case name="c47">
                                                                                                  <case name="c48">
                                                                                                    <case name="c49">
                                                                                                      <case name="c50">
                                                                                                        <case name="c51">
                                                                                                          <case name="c52">
                                                                                                            <case name="c53">
                                                                                                              <case name="c54">
                                                                                                                <case name="c55">
                                                                                                                  <case name="c56">
                                                                                                                    <case name="c57">
                                                                                                                      <case name="c58">
                                                                                                                        <case name="c59">
                                                                                                                          <case name="c60">
                                                                                                                            <case name="c61">
                                                                                                                              <case name="c62">
                                                                                                                                <case name="c63">
                                                                                                                                  <case name="c64">
                                                                                                                                    <case name="c65">
                                                                                                                                      <case name="c66">
                                                                                                                                        <case name="c67">
                                                                                                                                          <case name="c68">
                                                                                                                                            <case name="c69">
                                                                                                                                            </case>
                                                                                                                                          </case>
                                                                                                                                        </case>
                                                                                                                                      </case>
                                                                                                                                    </case>
                                                                                                                                  </case>
                                                                                                                                </case>
                                                                                                                              </case>
                                                                                                                            </case>
                                                                                                                          </case>
                                                                                                                        </case>
                                                                                                                      </case>
                                                                                                                    </case>
                                                                                                                  </case>
                                                                                                                </case>
                                                                                                              </case>
                                                                                                            </case>
                                                                                                          </case>
                                                                                                        </case>
                                                                                                      </case>
                                                                                                    </case>
                                                                                                  </case>
                                                                                                </case>
                                                                                              </case>
                                                                                            </case>
                                                                                          </case>
                                                                                        </case>
                                                                                      </case>
                                                                                    </case>
                                                                                  </case>
                                                                                </case>
                                                                              </case>
                                                                            </case>
                                                                          </case>
                                                                        </case>
                                                                      </case>
                                                                    </case>
                                                                  </case>
                                                                </case>
                                                              </case>
                                                            </case>
                                                          </case>
                                                        </case>
                                                      </case>
                                                    </case>
                                                  </case>
                                                </case>
                                              </case>
                                            </case>
                                          </case>
                                        </case>
                                      </case>
                                    </case>
                                  </case>
                                </case>
                              </case>
                            </case>
                          </case>
                        </case>
                      </case>
                    </case>
                  </case>
                </case>
              </case>
            </case>
          </case>
        </case>
      </case>
    </case>
  </case>
</model>
