<?xml version="1.0"?>
<!-- VPL's List as a Calculate in a List box, and List Functions as calls of a service box with VPL's data connection: append, concatenate, reverse, get an item, and a remove past the end (tests/vpl/lists_test.cpp) -->
<ViewModel xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Program xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/view.html">
    <Name xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">program</Name>
    <Activities xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">
      <Activity>
        <Name>activity</Name>
        <IsRoot>true</IsRoot>
        <Notifications>
          <Notification><Name>Reversed</Name></Notification>
          <Notification><Name>Second</Name></Notification>
          <Notification><Name>Failed</Name></Notification>
        </Notifications>
        <Actions>
          <Action>
            <Name>Start</Name>
            <IsStartHandler>true</IsStartHandler>
            <Nodes>
              <Calculate><Name>ints</Name><Expression></Expression></Calculate>
              <Notify><Name>tell_list</Name><Notification>program.activity.Reversed</Notification></Notify>
              <Notify><Name>tell_item</Name><Notification>program.activity.Second</Notification></Notify>
              <Notify><Name>tell_fault</Name><Notification>program.activity.Failed</Notification></Notify>
            </Nodes>
            <Snippets>
              <Snippet>
                <Name>__use__1</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <NoOp><Name>noop</Name><Markers><Skip /></Markers></NoOp>
                      <Calculate><Name>list</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Calculate><Name>item</Name><Expression>4</Expression><Markers><Skip /></Markers></Calculate>
                      <Join><Name>join</Name><Markers><Skip /></Markers><Messages><Message><Name>List</Name></Message><Message><Name>Item</Name></Message></Messages></Join>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.ListFunctions.ListFunctions</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Vpl.ListFunctions.Append</Name></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                      <Connection><From>program.activity.Start.__use__1.snippet.noop.source</From><To>program.activity.Start.__use__1.snippet.list.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.list.source</From><To>program.activity.Start.__use__1.snippet.join.List.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.noop.source</From><To>program.activity.Start.__use__1.snippet.item.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.item.source</From><To>program.activity.Start.__use__1.snippet.join.Item.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.join.source</From><To>program.activity.Start.__use__1.snippet.call.in</To></Connection>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
              <Snippet>
                <Name>__use__2</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <NoOp><Name>noop</Name><Markers><Skip /></Markers></NoOp>
                      <Calculate><Name>list</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Calculate><Name>item</Name><Expression>9</Expression><Markers><Skip /></Markers></Calculate>
                      <Join><Name>join</Name><Markers><Skip /></Markers><Messages><Message><Name>List</Name></Message><Message><Name>Item</Name></Message></Messages></Join>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.ListFunctions.ListFunctions</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Vpl.ListFunctions.Append</Name></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                      <Connection><From>program.activity.Start.__use__2.snippet.noop.source</From><To>program.activity.Start.__use__2.snippet.list.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__2.snippet.list.source</From><To>program.activity.Start.__use__2.snippet.join.List.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__2.snippet.noop.source</From><To>program.activity.Start.__use__2.snippet.item.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__2.snippet.item.source</From><To>program.activity.Start.__use__2.snippet.join.Item.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__2.snippet.join.source</From><To>program.activity.Start.__use__2.snippet.call.in</To></Connection>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
              <Snippet>
                <Name>__use__3</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <NoOp><Name>noop</Name><Markers><Skip /></Markers></NoOp>
                      <Calculate><Name>list</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Calculate><Name>list2</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Join><Name>join</Name><Markers><Skip /></Markers><Messages><Message><Name>List</Name></Message><Message><Name>List2</Name></Message></Messages></Join>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.ListFunctions.ListFunctions</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Vpl.ListFunctions.Concatenate</Name></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                      <Connection><From>program.activity.Start.__use__3.snippet.noop.source</From><To>program.activity.Start.__use__3.snippet.list.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__3.snippet.list.source</From><To>program.activity.Start.__use__3.snippet.join.List.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__3.snippet.noop.source</From><To>program.activity.Start.__use__3.snippet.list2.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__3.snippet.list2.source</From><To>program.activity.Start.__use__3.snippet.join.List2.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__3.snippet.join.source</From><To>program.activity.Start.__use__3.snippet.call.in</To></Connection>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
              <Snippet>
                <Name>__use__4</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.ListFunctions.ListFunctions</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Vpl.ListFunctions.Reverse</Name></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
              <Snippet>
                <Name>__use__5</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <NoOp><Name>noop</Name><Markers><Skip /></Markers></NoOp>
                      <Calculate><Name>list</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Calculate><Name>index</Name><Expression>1</Expression><Markers><Skip /></Markers></Calculate>
                      <Join><Name>join</Name><Markers><Skip /></Markers><Messages><Message><Name>List</Name></Message><Message><Name>Index</Name></Message></Messages></Join>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.ListFunctions.ListFunctions</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Vpl.ListFunctions.GetItem</Name></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                      <Connection><From>program.activity.Start.__use__5.snippet.noop.source</From><To>program.activity.Start.__use__5.snippet.list.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__5.snippet.list.source</From><To>program.activity.Start.__use__5.snippet.join.List.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__5.snippet.noop.source</From><To>program.activity.Start.__use__5.snippet.index.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__5.snippet.index.source</From><To>program.activity.Start.__use__5.snippet.join.Index.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__5.snippet.join.source</From><To>program.activity.Start.__use__5.snippet.call.in</To></Connection>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
              <Snippet>
                <Name>__use__6</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <NoOp><Name>noop</Name><Markers><Skip /></Markers></NoOp>
                      <Calculate><Name>list</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Calculate><Name>index</Name><Expression>value.Count</Expression><Markers><Skip /></Markers></Calculate>
                      <Join><Name>join</Name><Markers><Skip /></Markers><Messages><Message><Name>List</Name></Message><Message><Name>Index</Name></Message></Messages></Join>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.ListFunctions.ListFunctions</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Vpl.ListFunctions.Remove</Name></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                      <Connection><From>program.activity.Start.__use__6.snippet.noop.source</From><To>program.activity.Start.__use__6.snippet.list.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__6.snippet.list.source</From><To>program.activity.Start.__use__6.snippet.join.List.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__6.snippet.noop.source</From><To>program.activity.Start.__use__6.snippet.index.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__6.snippet.index.source</From><To>program.activity.Start.__use__6.snippet.join.Index.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__6.snippet.join.source</From><To>program.activity.Start.__use__6.snippet.call.in</To></Connection>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
            </Snippets>
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.ints.sink</To></Connection>
              <Connection><From>program.activity.Start.ints.source</From><To>program.activity.Start.__use__1.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__1.snippet.call.iftype.out</From><To>program.activity.Start.__use__2.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__2.snippet.call.iftype.out</From><To>program.activity.Start.__use__3.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__3.snippet.call.iftype.out</From><To>program.activity.Start.__use__4.snippet.call.in</To></Connection>
              <Connection><From>program.activity.Start.__use__4.snippet.call.iftype.out</From><To>program.activity.Start.tell_list.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__4.snippet.call.iftype.out</From><To>program.activity.Start.__use__5.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__5.snippet.call.iftype.out</From><To>program.activity.Start.tell_item.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__4.snippet.call.iftype.out</From><To>program.activity.Start.__use__6.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__6.snippet.call.iftype.fault</From><To>program.activity.Start.tell_fault.sink</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
  <ProgramView>
    <Activities>
      <Activity>
        <Actions>
          <Action>
            <Model>program.activity.Start</Model>
            <Boxes>
              <Box><Left>40</Left><Top>60</Top><Calculate><Model>program.activity.Start.ints</Model><Kind>List</Kind><CreateKind><Type><Name>System.Int32</Name></Type></CreateKind></Calculate></Box>
              <Box><Left>200</Left><Top>60</Top><UseActivity><Model>program.activity.Start.__use__1</Model></UseActivity></Box>
            </Boxes>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </ProgramView>
</ViewModel>
